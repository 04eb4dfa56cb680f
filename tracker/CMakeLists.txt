homing_library(NAME tracker
  SOURCES
    src/edge/edge_modality.cpp
    src/edge/edge_params.cpp
    src/edge/edge_tracker.cpp
    src/edge/moving_edge.cpp
    src/edge/pose_optimizer.cpp
  DEPS homing::models opencv_core opencv_imgproc opencv_calib3d
  PRIVATE_DEPS fmt::fmt)
