# Reading scenario files: YAML fields with their positions, ranges and log, the scenario
# and kind protocol, and the field readers kinds share.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
homing_library(NAME scenario_config SOURCES ${sources}
  DEPS homing::core homing::fixtures homing::sim homing::tracker yaml-cpp fmt::fmt)
