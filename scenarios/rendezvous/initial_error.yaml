# The imperfect start on seed 004's nominal approach: the tracker's first pose is
# 2 % of the distance and 3 deg off the truth, in random directions; the first 30 frames
# (2 s from 1.56 m) are tracked again from 100 such starts (draws 0-99 of seed 1), each
# scored against the truth: converged when every frame from one before frame 15 on is
# within the nominal accuracy (x, y < 0.04 %, z < 0.25 %, rotation < 1 deg).
kind: open_loop
name: initial_error
seed: 1
configuration: C2          # seed 004 Table I: two models switching at 0.43 m
rate_hz: 15
speed_m_s: 0.015
trajectory:
  start_distance_m: 1.56
  flyaround_distance_m: 0.62
  final_distance_m: 0.135
  approach_angle_deg: 35
target:
  wing_angle_deg: 0
render:
  supersampling: 2
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - at_s: 0
    ambient: 0.03
    sun_direction: [0.35, 0.25, 0.9]
    sun_irradiance: 1.0
max_frames: 30
initial_error:
  translation_pct: 2.0
  rotation_deg: 3.0
  seed: 1
  monte_carlo_starts: 100
  converge_within_frames: 15
