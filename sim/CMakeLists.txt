find_package(TBB REQUIRED)
homing_library(NAME sim
  SOURCES
    src/lighting.cpp
    src/renderer.cpp
    src/rover_world.cpp
    src/sensor.cpp
    src/visible_edges.cpp
  DEPS homing::models opencv_core opencv_imgproc
  PRIVATE_DEPS TBB::tbb fmt::fmt)
