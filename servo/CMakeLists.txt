homing_library(NAME servo
  SOURCES src/approach_planner.cpp src/features.cpp src/proportional_steering.cpp src/servo_law.cpp
  DEPS homing::core)
