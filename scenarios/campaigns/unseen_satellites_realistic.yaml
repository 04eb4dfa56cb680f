# The generalisation campaign (unseen_satellites.yaml: satellites 1000-1099 of the test split,
# the same drawn suns, mesh-only bands, the default tracker) with rendezvous/realistic.yaml's
# imperfect camera and start: lens distortion, defocus and motion blur in the images, the
# tracker told a calibration 0.5 % off in focal length, 2 px in the principal point and 10 %
# in k1, and each run started 2 % / 3 deg off the true first pose (drawn per run). The
# targets are those of unseen_satellites.yaml. About 1.5 CPU-minutes a run.
campaign: unseen_satellites_realistic
scenario: ../rendezvous/generated_nominal.yaml
runs: 100
seed: 1
set:
  name: generated_realistic
  render.distortion: {k1: -0.12, k2: 0.05, p1: 0.0008, p2: -0.0005, k3: 0.0}
  render.defocus_sigma_px: 0.7
  render.motion_blur_px: 1.5
  render.motion_blur_angle_deg: 30
  calibration_error: {focal_pct: 0.5, principal_point_px: [2.0, 0.0], k1_pct: 10}
  initial_error: {translation_pct: 2.0, rotation_deg: 3.0, seed: 1}
vary:
  - {field: target.generate.seed, index_from: 1000}
  - {field: "lighting[0].sun_direction[0]", uniform: [-0.6, 0.6]}
  - {field: "lighting[0].sun_direction[1]", uniform: [-0.6, 0.6]}
  - {field: initial_error.seed, index: true}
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
