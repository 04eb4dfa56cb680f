# Seed 004 IV.C.2's singular orientation on the relay satellite: its wing turned 90 deg
# about its axis, so that on the docking axis the panels are seen edge-on, as single edges.
# Otherwise relay_nominal.yaml.
kind: open_loop
name: relay_singular
seed: 1
rate_hz: 15
speed_m_s: 0.015
trajectory:
  start_distance_m: 1.56
  flyaround_distance_m: 0.62
  final_distance_m: 0.135
  approach_angle_deg: 35
target:
  mesh: ../../models/data/relay_edge_on_1_50.obj
  docking_axis: [0, 0, 1]
  # seed 004 Table I's C2 bands (far above 0.43 m, near below) and R, K; the far level samples
  # every 5 px, not 10: the relay spans under half the mock-up (0.25 m to 0.58 m), and S 10 leaves 14-28 sites at 1.5 m
  models:
    - {cao: ../../models/data/relay_edge_on_far.cao, name: far, min_distance_m: 0.43,
       search_range_px: 6, sample_step_px: 5, max_iterations: 5}
    - {cao: ../../models/data/relay_edge_on_near.cao, name: near, max_distance_m: 0.43,
       search_range_px: 11, sample_step_px: 8, max_iterations: 5}
render:
  supersampling: 2
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - at_s: 0
    ambient: 0.03
    sun_direction: [0.35, 0.25, 0.9]
    sun_irradiance: 1.0
