# The closed-loop rendezvous of strong_light.yaml with the imperfect camera and
# start: renders through a distorted lens (radial and tangential), defocus (sigma 0.7 px)
# and a 1.5 px motion blur; the tracker told a calibration 0.5 % off in focal length,
# 2 px in principal point and 10 % in k1; its first pose 2 % and 3 deg off the truth. The
# servo acts on the tracked pose only, so the calibration error reaches the docking
# pose: the docking error is scored against the true pose.
kind: closed_loop
name: realistic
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
  distortion: {k1: -0.12, k2: 0.05, p1: 0.0008, p2: -0.0005, k3: 0.0}
  defocus_sigma_px: 0.7
  motion_blur_px: 1.5
  motion_blur_angle_deg: 30
lighting:
  - {at_s: 0, ambient: 0.03, sun_direction: [0.35, 0.25, 0.9], sun_irradiance: 1.0}
calibration_error:
  focal_pct: 0.5
  principal_point_px: [2.0, 0.0]
  k1_pct: 10
initial_error: {translation_pct: 2.0, rotation_deg: 3.0, seed: 1}
