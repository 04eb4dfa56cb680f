# Seed 003 (chapter 4, Table 1): continuous driving to a rock with one forward 320x240
# camera and the radial-basis-function neural-network tracker. Two features on the rock,
# 12 cm left and right of its centre, are designated in the first frame with their
# distance (simulated from the truth: the seed's premise of a stereo map); every frame
# (5 Hz, 0.15 m/s) both are tracked, the proportional law alpha = k1 k2 mean(x) steers
# toward their centroid, and the drive ends when D* = C / (x2 - x1) reaches 1.2 m. Five
# runs on hard ground and five on a sandy 8 deg slope where a quarter of every step slips
# (the wheel encoders do not see it, D* does), for each extractor and for NCC.
kind: nn_tracker
name: nn_tracker
seed: 3
world:
  size_m: 30
  cell_m: 0.1
  undulation_m: 0.04
  sun_elevation_deg: 40
  sun_azimuth_deg: 150
  rocks:
    - {x_m: 0.0, y_m: 0.0, radii_m: [0.45, 0.65, 0.42], bumpiness: 0.15, seed: 3}
camera: {width_px: 320, height_px: 240, hfov_deg: 28, forward_m: 0.25, height_m: 0.10, tilt_deg: 7}
drive:
  frame_rate_hz: 5
  speed_m_s: 0.15
  k1: 2.0
  max_steering_deg: 30
  start_distance_m: 6.0
  start_bearing_deg: 6.0
  goal_distance_m: 1.2
  goal_tolerance_m: 0.3
  feature_half_separation_m: 0.12
  heading_sigma_deg: 0.05
  max_frames: 400
  max_lost_frames: 25
surfaces:
  - {name: hard, terrain: flat, runs: 5, slip_mean: 0.0, slip_sigma: 0.01}
  - {name: sandy_slope, terrain: shallow_incline, slope_deg: 8, runs: 5, slip_mean: 0.25, slip_sigma: 0.1}
extractors: [HV, HVMean, HVMeanGradient, NCC]
rbf:
  roi_width_px: 16
  roi_height_px: 16
  search_radius_px: 12
  counter_example_px: 4
  weak_hits: 3
  strong_hits: 10
  lost_reaction: enlarge_search
  enlarge_factor: 1.5
  max_search_radius_px: 48
ncc: {template_px: 21, min_score: 0.7}
wrong_px: 5
