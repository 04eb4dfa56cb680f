# A probe of the start check under rendezvous/realistic.yaml's lens and blur (distortion the
# tracker knows, defocus 0.7 px, motion blur 1.5 px; no calibration error, no start error):
# the first frame of the nominal approach, started at the exact true pose, on the tuning
# split's satellites 10-23 under the nominal sun. Each run's frames.csv gives the state, the
# reason and the start check's chamfer score (docs/results/rendezvous.md). Seconds a run.
campaign: realistic_start_tuning
scenario: ../rendezvous/generated_nominal.yaml
runs: 14
seed: 1
set:
  name: realistic_start
  max_frames: 1
  render.distortion: {k1: -0.12, k2: 0.05, p1: 0.0008, p2: -0.0005, k3: 0.0}
  render.defocus_sigma_px: 0.7
  render.motion_blur_px: 1.5
  render.motion_blur_angle_deg: 30
vary:
  - {field: target.generate.seed, index_from: 10}
metrics:
  tracked_frames: tracked_frames
  lost_frames: lost_frames
  uncertain_frames: uncertain_frames
