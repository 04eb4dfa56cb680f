# The line models from the mesh alone: nominal.yaml's approach around the shipped
# mock-up given as its mesh file only, no .cao: each band's edges are the mesh's creases
# (faces meeting at more than 30 deg) and open boundaries, closed coplanar chains turned
# into circles, the detail chosen for the band's distance (edges under 4 px dropped; of
# near-parallel edges or concentric rims closer than the search range, one kept);
# visibility by ray casts against the same mesh. Seed 004 C2's bands and S, R, K.
kind: open_loop
name: mesh_only
seed: 1
rate_hz: 15
speed_m_s: 0.015
trajectory:
  start_distance_m: 1.56
  flyaround_distance_m: 0.62
  final_distance_m: 0.135
  approach_angle_deg: 35
target:
  mesh: ../../models/data/mockup_1_50.obj
  models:
    - {name: far, min_distance_m: 0.43, search_range_px: 6, sample_step_px: 10, max_iterations: 5}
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
