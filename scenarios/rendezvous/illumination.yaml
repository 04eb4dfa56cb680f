# Seed 004 IV.C.3 (Figs. 8 and 12): the nominal approach under six abrupt illumination
# changes, at t = 7, 45, 52, 57, 74 and 88 s, between good light and low light in which the
# solar panels vanish. The multi-model solution: C2's two models, the near one (bus,
# docking ring, the four antenna rims) forced while the light is low, the distance deciding
# again when it returns. illumination_single.yaml runs the same frames with one model.
kind: open_loop
name: illumination
seed: 1
configuration: C2
switch_models_on_light_change: true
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
