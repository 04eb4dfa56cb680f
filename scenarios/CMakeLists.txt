find_package(TBB REQUIRED)

# Each kind is one source in src/kinds/ (and one line in src/kinds/kind_list.inc).
file(GLOB HOMING_KIND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/kinds/*.cpp)

homing_library(NAME scenarios
  SOURCES
    ${HOMING_KIND_SOURCES}
    src/scenario_fields.cpp
    src/gallery.cpp
    src/imperfect_camera.cpp
    src/lab_fixtures.cpp
    src/arm_scene.cpp
    src/closed_loop.cpp
    src/model_export.cpp
    src/open_loop.cpp
    src/overlay.cpp
    src/point_approach.cpp
    src/rover.cpp
    src/rover_config.cpp
    src/rover_data_set.cpp
    src/rover_drive.cpp
    src/rover_drive_outputs.cpp
    src/rover_images.cpp
    src/rover_peers.cpp
    src/rover_products.cpp
    src/rover_rig.cpp
    src/hazcam_rig.cpp
    src/rover_scenario_file.cpp
    src/nn_drive.cpp
    src/nn_drive_config.cpp
    src/nn_drive_file.cpp
    src/nn_drive_outputs.cpp
    src/rover_slopes.cpp
    src/run_summary.cpp
    src/scenario_file.cpp
    src/sequence.cpp
    src/start_monte_carlo.cpp
    src/stereo_sequence.cpp
    src/stereo_sequence_file.cpp
    src/vo_images.cpp
    src/tracking_loop.cpp
    src/translation_sweep.cpp
    src/target.cpp
    src/target_file.cpp
    src/yaml_fields.cpp
    src/field_log_yaml.cpp
    src/field_ranges.cpp
    src/run_progress.cpp
    src/run_report.cpp
    src/scenario_references.cpp
    src/scenario_check.cpp
    src/campaign_file.cpp
    src/campaign_run.cpp
    src/campaign_table.cpp
    src/validate_file.cpp
  DEPS homing::core homing::models homing::sim homing::tracker homing::servo homing::arm yaml-cpp
       nlohmann_json::nlohmann_json fmt::fmt opencv_imgcodecs opencv_imgproc opencv_videoio opencv_tracking
  PRIVATE_DEPS TBB::tbb)

