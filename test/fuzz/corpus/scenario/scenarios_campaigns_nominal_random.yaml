# The randomized nominal approach (seed 004 IV.B): the tracker starts up to 2 % of the
# distance and 3 deg off the truth, the sun's irradiance and the sensor's read noise
# vary, each run with its own render noise (seed + index). `set` keeps a run to the first
# 60 frames (4 s from 1.56 m: acquisition and the first model); drop it for the whole
# 1804-frame approach (about 3.4 CPU-minutes a run here).
campaign: nominal_random
scenario: ../rendezvous/nominal.yaml
runs: 200
seed: 1
set:
  max_frames: 60
  initial_error.monte_carlo_starts: 0
vary:
  - {field: initial_error.translation_pct, uniform: [0.0, 2.0]}
  - {field: initial_error.rotation_deg, uniform: [0.0, 3.0]}
  - {field: initial_error.seed, index: true}
  - {field: "lighting[0].sun_irradiance", uniform: [0.7, 1.3]}
  - {field: render.read_noise_electrons, choice: [4, 8, 16]}
metrics:
  tracked_frames: tracked_frames
  false_confident_frames: false_confident_frames
  x_pct_max: error.x_pct.max
  z_pct_max: error.z_pct.max
  rot_y_deg_max: error.rot_y_deg.max
success:
  - {metric: z_pct_max, max: 0.5}
  - {metric: rot_y_deg_max, max: 2.0}
