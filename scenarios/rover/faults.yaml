# Seed 000's fault table and seed 001 4.6, 5.5 on one straight traverse (10 m to 2.3 m in
# 10 % steps: stops 0-14, four targets). Each fault ends in its documented state (docs/results/rover.md,
# "Faults"), never a crash, never a false success. With N = 2, two updates in a row
# without the target are survived and a third fails (the test suite runs that case):
#  - right image lost at stops 2-3: no stereo (criterion 2): LOST twice, the 2-D track
#    goes on and the previous 3-D point stands; NORMAL again at stop 4;
#  - left image lost at stop 5: NCC fails (criterion 1): LOST, the pose estimate carries
#    the target; NORMAL again at stop 6;
#  - a cloud over the sun at stops 7-9: the sunlight drops to 15 %, the shadows fade (the
#    cause of seed 001's one Table II failure on the oblique path);
#  - an occluder over the rock at stops 11-12: LOST twice, NORMAL again at stop 13.
kind: rover
name: faults
seed: 5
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
motion:
  type: straight
  start_distance_m: 10.0
  end_distance_m: 2.3
  step_fraction: 0.10
  skips: [0]
targets:
  rock: 0
  count: 4
trackers:
  - {name: flown, warp: scale_roll}
  - {name: flown_fit, warp: scale_roll, subpixel: gradient_affine, subpixel_sigma_px: 8}
  - {name: flown_affine, warp: scale_roll, affine_refinement: true}
faults:
  - {kind: right_dropout, stops: [2, 3]}
  - {kind: left_dropout, stops: [5, 5]}
  - {kind: cloud, stops: [7, 9], sun_fraction: 0.15}
  - {kind: occlusion, stops: [11, 12]}
