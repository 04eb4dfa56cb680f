# Seed 004 IV.E, Fig. 9 (a)-(c): the closed-loop rendezvous under strong light. The camera
# on the Viper 850 (on a 1.6 m rail) starts 1.2 m from the mock-up, 20 deg off the docking
# axis with the target 2 deg off the image centre; the edge tracker (C2) feeds the
# 2 1/2 D servo through the three phases to the docking distance (0.135 m, 56 m in space)
# at the seed's forced-translation speed (0.10 m/s in space, 3.75 mm/s in the lab).
kind: closed_loop
name: strong_light
seed: 1
law: 2.5d            # 2.5d | pbvs | ibvs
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
render:
  supersampling: 1
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - {at_s: 0, ambient: 0.03, sun_direction: [0.35, 0.25, 0.9], sun_irradiance: 1.0}
