# Generalisation to satellites homing was never tuned on: 100 generated satellites of the
# test split (seeds 1000-1099, models/satellite_generator.hpp), each on seed 004's nominal
# approach from 1.56 m to docking (1804 frames) under its own sun on the approach side, line
# models from the mesh alone, one tracker configuration for all (the defaults). The targets
# (docs/results/rendezvous.md): at least 95 of 100 held from start to dock (no FAILED frame),
# at least 95 % of all frames within seed 004's bar (x, y < 0.08 %, z < 0.5 %, 2 deg), no
# frame NORMAL beyond 1 % / 2 deg. About 1 CPU-minute a run.
campaign: unseen_satellites
scenario: ../rendezvous/generated_nominal.yaml
runs: 100
seed: 1
vary:
  - {field: target.generate.seed, index_from: 1000}
  - {field: "lighting[0].sun_direction[0]", uniform: [-0.6, 0.6]}
  - {field: "lighting[0].sun_direction[1]", uniform: [-0.6, 0.6]}
metrics:
  frames: frames
  tracked_frames: tracked_frames
  failed_frames: failed_frames
  lost_frames: lost_frames
  reacquisitions: reacquisitions
  reacquisition_frames: reacquisition_frames
  frames_within_seed_bar: frames_within_seed_bar
  frames_within_c2: frames_within_c2
  normal_while_wrong: false_confident_frames
  uncertain_frames: uncertain_frames
  uncertain_within_seed_bar: uncertain_within_seed_bar_frames
  z_pct_max: error.z_pct.max
  rot_y_deg_max: error.rot_y_deg.max
success:
  - {metric: failed_frames, max: 0}
  - {metric: normal_while_wrong, max: 0}
