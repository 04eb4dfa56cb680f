homing_library(NAME core
  SOURCES
    src/atomic_file.cpp
    src/cahv_camera.cpp
    src/camera.cpp
    src/camera_conversion.cpp
    src/camera_io.cpp
    src/camera_io_jpl.cpp
    src/camera_text.cpp
    src/camera_storage.cpp
    src/stereo_extrinsics.cpp
    src/yaml_nesting.cpp
    src/camera_ray.cpp
    src/image_pyramid.cpp
    src/input_error.cpp
    src/pinhole_camera.cpp
    src/placed_camera.cpp
    src/pose_perturbation.cpp
    src/calibration_error.cpp
    src/pose_io.cpp
    src/robust_weights.cpp
    src/scheduler.cpp
    src/se3.cpp
    src/so3.cpp
    src/stereo.cpp
    src/stop_request.cpp
    src/subpixel_peak.cpp
    src/svd.cpp
  DEPS Eigen3::Eigen opencv_core opencv_imgproc fmt::fmt OpenMP::OpenMP_CXX yaml-cpp
  PRIVATE_DEPS PkgConfig::PUGIXML)
