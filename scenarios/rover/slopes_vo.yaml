# Seed 001 section 5.5 and Table II: the four terrain types with their slip, 26 trials as
# in the seed (flat 11, shallow 4, steep 6, oblique 5). Each trial: a straight traverse
# at the large rock from 10 m to 2.3 m in steps of 10 % of the distance (seed 001 5.4),
# four targets, its own seed and slip draws. As the seed ran it: the pose estimate is
# stereo visual odometry on the navcam pair of each stop (tracker/vo), seeded by
# wheels and IMU and falling back to them on a failed step; summary.json's "vo" block
# beside "wheel", the wheels-and-IMU estimate on the same draws (slopes.yaml runs that).
kind: rover_slopes
name: slopes_vo
pose_estimator: vo  # stereo visual odometry on the navcam pairs, seeded by wheels and IMU
seed: 11
world:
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
terrains:
  - {terrain: flat, trials: 11, slip_mean: 0.0, slip_sigma: 0.02}
  - {terrain: shallow_incline, trials: 4, slope_deg: 8, slip_mean: 0.1, slip_sigma: 0.05}
  - {terrain: steep_incline, trials: 6, slope_deg: 18, slip_mean: 0.4, slip_sigma: 0.3}
  - {terrain: oblique_path, trials: 5, slope_deg: 12, slip_mean: 0.15, slip_sigma: 0.1}
