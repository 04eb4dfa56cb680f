# The second satellite from its mesh alone: relay_nominal.yaml's approach, the relay
# given as its mesh file only, each band's edges derived from the mesh (as mesh_only.yaml).
kind: open_loop
name: relay_mesh_only
seed: 1
rate_hz: 15
speed_m_s: 0.015
trajectory:
  start_distance_m: 1.56
  flyaround_distance_m: 0.62
  final_distance_m: 0.135
  approach_angle_deg: 35
target:
  mesh: ../../models/data/relay_1_50.obj
  models:   # as relay_nominal.yaml's bands: the far one sampled every 5 px
    - {name: far, min_distance_m: 0.43, search_range_px: 6, sample_step_px: 5, max_iterations: 5}
    - {name: near, max_distance_m: 0.43, search_range_px: 11, sample_step_px: 8, max_iterations: 5}
render:
  supersampling: 2
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - at_s: 0
    ambient: 0.03
    sun_direction: [0.35, 0.25, 0.9]
    sun_irradiance: 1.0
