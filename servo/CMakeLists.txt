# Visual-servo laws and the approach planner land with issue 5.
homing_library(NAME servo DEPS homing::models)
