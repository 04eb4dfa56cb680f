# Seed 004 IV.E from the seed's own start: the camera 1.56 m from the mock-up (642 m in
# space), 35 deg off the docking axis, the target 2 deg off the image centre, then the three
# phases to the docking distance (0.135 m, 56 m) under strong light. The mock-up stands
# 0.45 m to the side of the rail, lower and farther along it than in strong_light.yaml, so
# that the Viper 850 on its carriage reaches the whole 35 deg approach line.
kind: closed_loop
name: seed_approach
seed: 1
law: 2.5d            # 2.5d | pbvs | ibvs
lambda: 0.6
rate_hz: 15
start_distance_m: 1.56
approach_angle_deg: 35
start_offset_deg: 2
flyaround_distance_m: 0.62
final_distance_m: 0.135
max_speed_space_m_s: 0.10
max_rotation_deg_s: 3
max_time_s: 900
lab:
  rail_length_m: 1.6
  mockup_position_m: [0.45, 0.6, 2.2]
render:
  supersampling: 1
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - {at_s: 0, ambient: 0.03, sun_direction: [0.35, 0.25, 0.9], sun_irradiance: 1.0}
