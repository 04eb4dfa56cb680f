# Seed 001 section 5.3: turn-in-place motions beside the rock (5 m away), 90 deg in 5 deg
# steps with the mast's pan compensating; 5 to 45 deg steps by skipping images. The image
# barely changes; what limits the step is the pose estimate (the gyro's heading error).
kind: rover
name: turn_in_place
seed: 3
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
motion:
  type: turn_in_place
  start_distance_m: 5.0
  arc_deg: 90
  step_deg: 5
  skips: [0, 1, 2, 4, 8]
  heading_sigma_deg: 0.2
targets:
  rock: 0
  count: 12
trackers:
  - {name: ncc_scale, warp: scale}
  - {name: flown, warp: scale_roll}
  - {name: flown_affine, warp: scale_roll, affine_refinement: true}
  - {name: flown_fit, warp: scale_roll, subpixel: gradient_affine, subpixel_sigma_px: 8}
peers:
  - {name: csrt, type: csrt, box_px: 21}
  - {name: kcf, type: kcf, box_px: 21}
