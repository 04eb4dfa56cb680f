# Serial-chain kinematics (6-DOF arm, pan/tilt mast) land with issue 5.
homing_library(NAME arm DEPS homing::models)
