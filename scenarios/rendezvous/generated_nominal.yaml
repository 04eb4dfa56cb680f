# The nominal approach (seed 004 IV.B, as nominal.yaml: start 1.56 m, fly-around at 0.62 m,
# dock at 0.135 m) on a generated satellite (models/satellite_generator.hpp): the tracker
# gets its line models from the mesh alone (its far and near bands, fixtures/target.hpp).
# Seeds below 1000 are the tuning split; campaigns/unseen_satellites.yaml runs this file on
# seeds from 1000 on, the test split, under a drawn sun.
kind: open_loop
name: generated_nominal
seed: 1
rate_hz: 15
speed_m_s: 0.015
trajectory:
  start_distance_m: 1.56
  flyaround_distance_m: 0.62
  final_distance_m: 0.135
  approach_angle_deg: 35
target:
  generate: {seed: 7}
render:
  supersampling: 2
  read_noise_electrons: 8
  shot_noise: true
lighting:
  - at_s: 0
    ambient: 0.03
    sun_direction: [0.35, 0.25, 0.9]
    sun_irradiance: 1.0
