# Seed 004 IV.C.3, the single-model solution: illumination.yaml's approach and light changes
# tracked with one (detailed) model throughout, for Fig. 12's comparison.
kind: open_loop
name: illumination_single
seed: 1
configuration: C1
switch_models_on_light_change: false
rate_hz: 15
speed_m_s: 0.015
trajectory:
  start_distance_m: 1.56
  flyaround_distance_m: 0.62
  final_distance_m: 0.135
  approach_angle_deg: 35
render:
  supersampling: 2
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - {at_s: 0,  ambient: 0.03, sun_direction: [0.35, 0.25, 0.9], sun_irradiance: 1.0}
  - {at_s: 7,  ambient: 0.02, sun_direction: [-0.25, 0.3, 0.92], sun_irradiance: 0.25}
  - {at_s: 45, ambient: 0.03, sun_direction: [0.35, 0.25, 0.9], sun_irradiance: 1.0}
  - {at_s: 52, ambient: 0.02, sun_direction: [-0.25, 0.3, 0.92], sun_irradiance: 0.25}
  - {at_s: 57, ambient: 0.03, sun_direction: [0.2, -0.3, 0.93], sun_irradiance: 1.0}
  - {at_s: 74, ambient: 0.02, sun_direction: [-0.25, 0.3, 0.92], sun_irradiance: 0.25}
  - {at_s: 88, ambient: 0.03, sun_direction: [0.35, 0.25, 0.9], sun_irradiance: 1.0}
