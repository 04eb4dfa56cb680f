homing_library(NAME tracker
  SOURCES
    src/edge/acquisition.cpp
    src/edge/edge_modality.cpp
    src/edge/edge_params.cpp
    src/edge/edge_pyramid_modality.cpp
    src/edge/illumination_monitor.cpp
    src/edge/moving_edge.cpp
    src/edge/oriented_chamfer.cpp
    src/edge/presets.cpp
    src/health_policy.cpp
    src/klt/klt_entry.cpp
    src/klt/klt_modality.cpp
    src/modality_registry.cpp
    src/model_tracker.cpp
    src/pose_optimizer.cpp
    src/target/affine_refiner.cpp
    src/target/ncc.cpp
    src/target/point_stereo_match.cpp
    src/target/point_stereo_tracker.cpp
    src/target/profile_features.cpp
    src/target/rbf_network.cpp
    src/target/rbf_tracker.cpp
    src/target/template_warp.cpp
    src/target/two_feature_range.cpp
    src/target/visual_target_tracker.cpp
    src/vo/features.cpp
    src/vo/patch_match.cpp
    src/vo/stereo_motion_modality.cpp
    src/vo/stereo_points.cpp
    src/vo/visual_odometry.cpp
  DEPS homing::models opencv_core opencv_imgproc opencv_calib3d opencv_video
  PRIVATE_DEPS fmt::fmt)
# `omp simd` loops (the NCC sums of the search and of point stereo) without OpenMP's runtime.
set_source_files_properties(src/target/ncc.cpp src/target/point_stereo_match.cpp src/target/rbf_network.cpp PROPERTIES COMPILE_OPTIONS
                            -fopenmp-simd)
