# `homing campaign`: a scenario varied over draws and grids, run on threads or as a Slurm
# array, resumed, merged and tabled.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
homing_library(NAME campaign SOURCES ${sources}
  DEPS homing::scenarios nlohmann_json::nlohmann_json fmt::fmt PRIVATE_DEPS TBB::tbb)
