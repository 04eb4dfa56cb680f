# Seed 004 IV.B, the nominal approach: first translation on the optical axis toward the
# mock-up centre at 0.015 m/s and 15 Hz from 1.56 m to 0.62 m (642 m to 255 m in space),
# fly-around to the docking-port axis, final translation to 0.135 m (56 m); good light.
kind: open_loop
name: nominal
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
