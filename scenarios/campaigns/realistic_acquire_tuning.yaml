# A probe of acquisition through rendezvous/realistic.yaml's camera (lens, blur, the told
# calibration's error) from its 2 % / 3 deg start: the first 60 frames of the nominal
# approach on the tuning split's satellites 100-199 under drawn suns, each run's start drawn
# on its own. Each run's frames.csv gives the frame the start was accepted at and why the
# earlier ones were refused (docs/results/rendezvous.md). Seconds a run.
campaign: realistic_acquire_tuning
scenario: ../rendezvous/generated_nominal.yaml
runs: 100
seed: 1
set:
  name: realistic_acquire
  max_frames: 60
  render.distortion: {k1: -0.12, k2: 0.05, p1: 0.0008, p2: -0.0005, k3: 0.0}
  render.defocus_sigma_px: 0.7
  render.motion_blur_px: 1.5
  render.motion_blur_angle_deg: 30
  calibration_error: {focal_pct: 0.5, principal_point_px: [2.0, 0.0], k1_pct: 10}
  initial_error: {translation_pct: 2.0, rotation_deg: 3.0, seed: 1}
vary:
  - {field: target.generate.seed, index_from: 100}
  - {field: "lighting[0].sun_direction[0]", uniform: [-0.6, 0.6]}
  - {field: "lighting[0].sun_direction[1]", uniform: [-0.6, 0.6]}
  - {field: initial_error.seed, index: true}
metrics:
  tracked_frames: tracked_frames
  lost_frames: lost_frames
  failed_frames: failed_frames
  reacquisition_frames: reacquisition_frames
  uncertain_frames: uncertain_frames
success:
  - {metric: failed_frames, max: 0}
