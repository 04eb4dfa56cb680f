# homing::scenarios: the kinds found by name (src/kind_list.inc, one line each), reading
# and checking a scenario file with the files it names, and `homing validate`.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
homing_library(NAME scenarios SOURCES ${sources}
  DEPS homing::scenario_config homing::rendezvous_kinds homing::rover_kinds fmt::fmt)
