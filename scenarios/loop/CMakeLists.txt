# The one stop-and-track frame loop every kind runs, its recorder, progress and the
# overlay video.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
homing_library(NAME loop SOURCES ${sources}
  DEPS homing::core homing::tracker homing::sim nlohmann_json::nlohmann_json fmt::fmt opencv_imgproc opencv_videoio)
