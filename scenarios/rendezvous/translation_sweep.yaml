# Seed 004 IV.C.1, Table II: the largest lateral inter-frame motion of the target in the
# image (px/frame, camera x and y, orientation aligned with the docking axis) that the
# tracker still follows, at 0.3, 0.5, 0.9 and 1.3 m (124-535 m in space), for C1 and C2.
# Each trial starts at rest and moves at a constant image speed across 160 px; followed =
# every frame tracked within 1 % of the distance and 2 deg. Target: >= 2x the seed.
kind: translation_sweep
name: translation_sweep
seed: 1
configurations: [C1, C2]
distances_m: [0.3, 0.5, 0.9, 1.3]
axes: [x, y]
rate_hz: 15
travel_px: 160
max_speed_px: 96
resolution_px: 0.25
tracker:
  constant_velocity: true   # homing's large-motion options (the seed had neither)
  pyramid_levels: 3
render:
  supersampling: 2
  read_noise_electrons: 8
  shot_noise: true
