# Seed 004 IV.C.2: the singular orientation. The solar wings are turned 90 deg about their
# axis, so that on the docking axis the panels are seen edge-on, as single edges (Fig. 7):
# ambiguous contours during the first translation and the fly-around. Otherwise nominal,
# with KLT points on the model's faces beside the moving edges (ViSP's EDGE+KLT hybrid):
# with edges alone the fly-around drifts to 2.65 deg about y with the wings edge-on, 19
# frames past the 2 deg bound (docs/results/rendezvous.md).
kind: open_loop
name: singular
seed: 1
configuration: C2
rate_hz: 15
speed_m_s: 0.015
trajectory:
  start_distance_m: 1.56
  flyaround_distance_m: 0.62
  final_distance_m: 0.135
  approach_angle_deg: 35
target:
  wing_angle_deg: 90
tracker:
  modalities: [edge, klt]
render:
  supersampling: 2
  read_noise_electrons: 8
  shot_noise: true
