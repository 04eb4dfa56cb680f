# The tuning split's generalisation campaign: unseen_satellites.yaml on generated satellites
# 10-23 (seeds below 1000: tuning), under the same drawn suns. The tracker's confidence rule
# (tracker.health.confident_sigmas, confident_found_fraction) is fitted on its frames
# (scripts/fit_health.py) and nowhere else; docs/results/unseen_satellites.md has the fit.
campaign: unseen_satellites_tuning
scenario: ../rendezvous/generated_nominal.yaml
runs: 14
seed: 1
vary:
  - {field: target.generate.seed, index_from: 10}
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
