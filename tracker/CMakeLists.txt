# Every source under src/: a modality is a folder of its own (and one line in
# src/modality_list.inc).
file(GLOB_RECURSE HOMING_TRACKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

homing_library(NAME tracker
  SOURCES ${HOMING_TRACKER_SOURCES}
  DEPS homing::models opencv_core opencv_imgproc opencv_calib3d opencv_video
  PRIVATE_DEPS fmt::fmt)
# `omp simd` loops (the NCC sums of the search and of point stereo) without OpenMP's runtime.
set_source_files_properties(src/target/ncc.cpp src/target/point_stereo_match.cpp src/target/rbf_network.cpp PROPERTIES COMPILE_OPTIONS
                            -fopenmp-simd)
