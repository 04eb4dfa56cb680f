# The acquisition from a coarse prior: at the start of the nominal approach (1.56 m),
# 100 priors each with the range off by up to 20 %, the attitude by up to 30 deg and a
# bearing anywhere in the image (core::DrawCoarsePrior); the tracker acquires from each on
# the first frame (tracker/edge/acquisition.hpp: hypotheses from its own line model scored
# by oriented chamfer distance, the best refined) and tracks the next frames. A start
# acquires when every frame from one within the first 15 is within the nominal accuracy.
kind: open_loop
name: acquisition
seed: 1
configuration: C2
rate_hz: 15
speed_m_s: 0.015
max_frames: 20
trajectory:
  start_distance_m: 1.56
  flyaround_distance_m: 0.62
  final_distance_m: 0.135
  approach_angle_deg: 35
initial_error:
  monte_carlo_starts: 100
  converge_within_frames: 15
  coarse_prior: {range_pct: 20, attitude_deg: 30, anywhere_in_image: true, seed: 1}
render:
  supersampling: 2
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - at_s: 0
    ambient: 0.03
    sun_direction: [0.35, 0.25, 0.9]
    sun_irradiance: 1.0
