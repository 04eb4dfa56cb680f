# The closed-loop rendezvous (seed 004 IV.E, strong light) from randomized starts: the
# tracker's first pose up to 2 % / 3 deg off the truth, the calibration the tracker is
# given off the renderer's (focal, principal point, k1), the sun's irradiance; success:
# docked within 1 mm and 0.5 deg (the closed-loop target). A run flies the whole
# approach (several CPU-minutes): 50 runs are an overnight job on a small machine, or a
# job array (slurm/submit.sh).
campaign: closed_loop_random
scenario: ../closed_loop/strong_light.yaml
runs: 50
seed: 3
set:
  calibration_error.principal_point_px: [0.0, 0.0]
vary:
  - {field: initial_error.translation_pct, uniform: [0.0, 2.0]}
  - {field: initial_error.rotation_deg, uniform: [0.0, 3.0]}
  - {field: initial_error.seed, index: true}
  - {field: calibration_error.focal_pct, uniform: [-0.5, 0.5]}
  - {field: "calibration_error.principal_point_px[0]", uniform: [-2.0, 2.0]}
  - {field: "calibration_error.principal_point_px[1]", uniform: [-2.0, 2.0]}
  - {field: calibration_error.k1_pct, uniform: [-10.0, 10.0]}
  - {field: "lighting[0].sun_irradiance", uniform: [0.7, 1.3]}
metrics:
  final_t_m: final_error.t_m
  final_r_deg: final_error.r_deg
  converged: converged
  path_length_m: path_length_m
success:
  - {metric: final_t_m, max: 0.001}
  - {metric: final_r_deg, max: 0.5}
