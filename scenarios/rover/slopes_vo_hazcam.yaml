# Seed 001 section 5.5 and Table II as slopes_vo.yaml (the same 26 trials, seeds and slip
# draws), with visual odometry on the body-fixed hazcam pair instead of the mast's navcams
# (VO on the wide, near-field cameras): 640x480, 100 deg across, 12 cm apart,
# 0.6 m up and 0.45 m ahead of the body's centre, 45 deg down at the ground in front of
# the wheels. The pair is rendered at each stop for VO only; the targets are still
# tracked on the navcams, pointed through VO's pose.
kind: rover_slopes
name: slopes_vo_hazcam
pose_estimator: vo  # stereo visual odometry, seeded by wheels and IMU
vo_cameras: hazcams
hazcam: {width_px: 640, height_px: 480, hfov_deg: 100, baseline_m: 0.12, forward_m: 0.45, height_m: 0.6, tilt_deg: 45}
vo_step_m: 0.4  # a hazcam pair at least every 0.4 m (the near field overlaps), between the stops too
vo:
  stereo_min_range_m: 0.4  # the near field: the nearest ground in view is 0.6 m away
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
