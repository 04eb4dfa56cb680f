# The rover slopes campaign (seed 001 Table II) on navcam visual odometry, randomized: each
# run is two trials on a steep incline whose slope and slip are drawn per run (the seed's
# 18 deg and 40 % +- 30 % bracket it), with its own terrain and slip draws (seed + index).
# Metrics: the flown and flown_fit trackers' failures, VO drift and convergence against
# the wheels' drift.
campaign: rover_slopes_random
scenario: ../rover/slopes_vo.yaml
runs: 20
seed: 7
set:
  terrains:
    - {terrain: steep_incline, trials: 2, slope_deg: 18, slip_mean: 0.4, slip_sigma: 0.3}
vary:
  - {field: "terrains[0].slope_deg", uniform: [12.0, 20.0]}
  - {field: "terrains[0].slip_mean", uniform: [0.2, 0.6]}
metrics:
  flown_failures: table[0].failures
  flown_fit_failures: table[1].failures
  vo_drift_pct_mean: vo.drift_pct_mean
  vo_drift_pct_max: vo.drift_pct_max
  vo_converged_pct: vo.converged_pct
  wheel_drift_pct_mean: wheel.drift_pct_mean
success:
  - {metric: vo_drift_pct_max, max: 1.0}
  - {metric: vo_converged_pct, min: 97.0}
