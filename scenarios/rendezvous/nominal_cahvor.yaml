# Seed 004 IV.B, the nominal approach (nominal.yaml) rendered and tracked through a CAHVOR camera
# with visible, decentred radial distortion (lab_cahvor.cahvor): the renderer traces its rays
# and the tracker projects through the same model; the same C2 targets apply.
kind: open_loop
name: nominal_cahvor
seed: 1
configuration: C2          # seed 004 Table I: two models switching at 0.43 m
camera: lab_cahvor.cahvor  # any camera file: OpenCV/ROS YAML, ViSP XML, JPL CAHV(OR)(E)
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
lighting:
  - at_s: 0
    ambient: 0.03
    sun_direction: [0.35, 0.25, 0.9]
    sun_irradiance: 1.0
