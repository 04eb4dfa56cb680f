# Seed 001 section 5.1: a straight traverse at a large rock from 10 m to about 2.3 m in
# steps of 5 % of the remaining distance, a navcam stereo pair at every stop; 20 targets
# on the rock in two lines; every tracker configuration on the same images, with images
# skipped for larger steps (skip N: 1 - 0.95^(N+1), up to 23 % at N = 4).
kind: rover
name: straight
seed: 1
world:
  terrain: flat
  size_m: 30
  cell_m: 0.1
  undulation_m: 0.04
  sun_elevation_deg: 40
  sun_azimuth_deg: 150
  rocks:
    - {x_m: 0.0, y_m: 0.0, radii_m: [0.45, 0.65, 0.42], bumpiness: 0.15, seed: 3}
    - {x_m: 2.5, y_m: 2.0, radii_m: [0.25, 0.3, 0.2], seed: 4}
    - {x_m: -3.0, y_m: -1.6, radii_m: [0.15, 0.2, 0.12], seed: 5}
navcam:
  supersampling: 1
motion:
  type: straight
  start_distance_m: 10.0
  end_distance_m: 2.3
  step_fraction: 0.05
  skips: [0, 1, 2, 3, 4]
targets:
  rock: 0
  count: 20
trackers:
  - {name: ncc, warp: none}
  - {name: ncc_scale, warp: scale}
  - {name: flown, warp: scale_roll}
  - {name: fdd, warp: none, search_px: 201, affine_refinement: true}
  - {name: flown_affine, warp: scale_roll, affine_refinement: true}
  - {name: flown_fit, warp: scale_roll, subpixel: gradient_affine, subpixel_sigma_px: 8}
  - {name: flown_fit_affine, warp: scale_roll, subpixel: gradient_affine, subpixel_sigma_px: 8, affine_refinement: true}
# OpenCV contrib's trackers on the same left images (2-D only: no prediction, no stereo),
# a 21-px box like homing's template; defaults, and a setting for grey texture.
peers:
  - {name: csrt, type: csrt, box_px: 21}
  - {name: csrt_tuned, type: csrt, box_px: 41, tuned: true}
  - {name: kcf, type: kcf, box_px: 21}
  - {name: kcf_tuned, type: kcf, box_px: 41, tuned: true}
# ViSP's vpTemplateTrackerZNCCForwardAdditional with an affine warp on the designation's
# fixed template (the peer of seed 000's affine stage; registered by the app when built
# with ViSP): ViSP's defaults, and a two-level pyramid with 100 iterations on a 41-px box.
  - {name: visp_zncc, type: visp_zncc, box_px: 21}
  - {name: visp_zncc_tuned, type: visp_zncc, box_px: 41, tuned: true}
