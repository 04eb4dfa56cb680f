# The realistic camera on seed 004's nominal approach: the renders come through a
# lens with radial and tangential distortion, a defocused optic (Gaussian, sigma 0.7 px)
# and a 1.5 px motion blur; the tracker is told a calibration that is off the renderer's
# by 0.5 % in focal length, 2 px in principal point and 10 % in k1; and its first pose is
# 2 % of the distance and 3 deg off the truth. Reported beside nominal in docs/results/rendezvous.md.
kind: open_loop
name: realistic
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
  distortion: {k1: -0.12, k2: 0.05, p1: 0.0008, p2: -0.0005, k3: 0.0}
  defocus_sigma_px: 0.7
  motion_blur_px: 1.5
  motion_blur_angle_deg: 30
lighting:
  - at_s: 0
    ambient: 0.03
    sun_direction: [0.35, 0.25, 0.9]
    sun_irradiance: 1.0
calibration_error:
  focal_pct: 0.5
  principal_point_px: [2.0, 0.0]
  k1_pct: 10
initial_error: {translation_pct: 2.0, rotation_deg: 3.0, seed: 1}
