# Seed 001 section 5.2: sideways crab motions encircling the rock at a 7 m radius, 70 deg
# in total, 5 deg of heading change per step while facing the rock; 5, 10 and 15 deg steps
# by skipping images; search windows of 200 and 600 px; 12 targets on the face seen from
# both ends of the arc, one of them on the rock's occluding boundary (the seed's badly
# selected target: the operating guideline says never to pick one there).
kind: rover
name: crab
seed: 2
world:
  terrain: flat
  size_m: 30
  cell_m: 0.1
  undulation_m: 0.04
  sun_elevation_deg: 40
  sun_azimuth_deg: 150
  rocks:
    - {x_m: 0.0, y_m: 0.0, radii_m: [0.45, 0.65, 0.42], bumpiness: 0.15, seed: 3}
    - {x_m: 2.2, y_m: 0.3, radii_m: [0.5, 0.7, 0.6], seed: 6}
    - {x_m: 2.5, y_m: 2.5, radii_m: [0.25, 0.3, 0.2], seed: 4}
    - {x_m: -3.0, y_m: -1.6, radii_m: [0.15, 0.2, 0.12], seed: 5}
motion:
  type: crab
  start_distance_m: 7.0
  arc_deg: 70
  step_deg: 5
  skips: [0, 1, 2]
targets:
  rock: 0
  count: 11
  boundary: 1
trackers:
  - {name: ncc_scale_200, warp: scale, search_px: 201}
  - {name: ncc_scale_600, warp: scale, search_px: 601}
  - {name: flown, warp: scale_roll, search_px: 201}
  - {name: flown_600, warp: scale_roll, search_px: 601}
  - {name: flown_affine, warp: scale_roll, search_px: 201, affine_refinement: true}
  - {name: flown_fit, warp: scale_roll, search_px: 201, subpixel: gradient_affine, subpixel_sigma_px: 8}
  - {name: flown_fit_affine, warp: scale_roll, search_px: 201, subpixel: gradient_affine, subpixel_sigma_px: 8, affine_refinement: true}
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
