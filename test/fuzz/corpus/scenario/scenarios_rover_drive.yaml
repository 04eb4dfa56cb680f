# Seed 001 sections 4.1 and 5.4, Table I on rendered images: the closed-loop targeted
# drive. Each run starts 10 m from the large rock at a bearing in [-15, 15] deg; the
# scientist picks a random pixel on the rock's face in the first left image; the flown
# tracker designates it by point stereo; then stop and track in steps of 10 % of the
# target distance (at most 1 m), the goal updated from the tracked target, until 2 m.
# The pose estimate is wheel odometry and the IMU (pose_estimator: vo runs visual odometry); 2 % (+-1 %) slip and 0.3 deg of
# heading error per step fool it (seed 001 Table I assumes 2 % navigation error). Each
# run is repeated without tracking: the goal stays where the designation put it.
kind: rover_drive
name: drive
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
motion:
  start_distance_m: 10.0
  slip_mean: 0.02
  slip_sigma: 0.01
  heading_sigma_deg: 0.3
targets:
  rock: 0
trackers:
  - {name: flown, warp: scale_roll}
  - {name: ncc, warp: none}
drive:
  runs: 8
  start_bearing_deg: 15
  goal_distance_m: 2.0
  step_fraction: 0.10
  navigator_max_step_m: 1.0
