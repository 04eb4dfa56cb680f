# The closed-loop rendezvous of strong_light.yaml flown on the relay satellite (the
# second target): its mesh and materials in the lab, its .cao bands in the tracker. The far
# band adds KLT points (as singular.yaml): the fly-around ends with the wing edge-on to the
# camera, where edges alone leave the pose's covariance too wide to vouch for it (UNCERTAIN),
# and the planner ends a phase only on poses the tracker vouches for.
kind: closed_loop
name: relay
seed: 1
law: 2.5d
lambda: 0.6
rate_hz: 15
start_distance_m: 1.2
approach_angle_deg: 20
start_offset_deg: 2
flyaround_distance_m: 0.62
final_distance_m: 0.135
max_speed_space_m_s: 0.10
max_rotation_deg_s: 3
max_time_s: 600
target:
  mesh: ../../models/data/relay_1_50.obj
  models:   # as relay_nominal.yaml, KLT points added on the far band
    - {cao: ../../models/data/relay_far.cao, name: far, min_distance_m: 0.43,
       search_range_px: 6, sample_step_px: 5, max_iterations: 5,
       modalities: [edge, klt]}
    - {cao: ../../models/data/relay_near.cao, name: near, max_distance_m: 0.43,
       search_range_px: 11, sample_step_px: 8, max_iterations: 5}
render:
  supersampling: 1
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - {at_s: 0, ambient: 0.03, sun_direction: [0.35, 0.25, 0.9], sun_irradiance: 1.0}
