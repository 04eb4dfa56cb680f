homing_library(NAME servo
  SOURCES src/features.cpp src/servo_law.cpp
  DEPS homing::core)
