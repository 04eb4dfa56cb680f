# Rover point-target approach (core only): stereo designation at 10 m, stop-and-track
# to 2 m with 10 % steps, CAHVOR navcams on a pointed mast, wheel odometry blind to slip.
# Every field is optional; the values here are the defaults.
kind: point_approach
name: navcam_10m_to_2m
seed: 1
monte_carlo_runs: 40
camera:
  width_px: 1024
  height_px: 768
  focal_length_m: 0.006      # seed 001 navcam
  pixel_size_m: 4.65e-6
  radial_k1: -0.02
  baseline_m: 0.20
  mast_height_m: 1.5
  pixel_noise_px: 0.2        # 1 sigma per coordinate
target:
  range_m: 10.0
  bearing_deg: 10.0
  height_m: 0.1
approach:
  goal_distance_m: 2.0
  tolerance_m: 0.01
  step_fraction: 0.10        # seed 001 section 5.4
  navigator_max_step_m: 1.0
  pose_estimator_max_step_m: 5.0
odometry:
  slip_mean: 0.05
  slip_sigma: 0.02
  heading_sigma_deg: 0.3
tracker:
  max_lost_updates: 2        # seed 001 section 4.6
  distance_tolerance_sigma: 3.0
