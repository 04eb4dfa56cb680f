find_package(GTest REQUIRED)
include(GoogleTest)
if(HOMING_PCH)
  homing_pch_source(NAME homing_pch_test HEADERS <gtest/gtest.h> DEPS GTest::gtest)
endif()

# homing_test(NAME name SOURCES ... LIBS ... [CXX17])
# CXX17 marks a ViSP oracle test: ViSP 3.5's headers do not compile as C++20+.
function(homing_test)
  cmake_parse_arguments(HT "CXX17" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${HT_NAME} ${HT_SOURCES})
  target_link_libraries(${HT_NAME} PRIVATE ${HT_LIBS} GTest::gtest GTest::gtest_main homing_warnings)
  target_compile_definitions(${HT_NAME} PRIVATE HOMING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${HT_NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  if(HT_CXX17)
    set_target_properties(${HT_NAME} PROPERTIES CXX_STANDARD 17)
    homing_speed_up(${HT_NAME})
  else()
    homing_speed_up(${HT_NAME} PCH homing_pch_test)
  endif()
  gtest_discover_tests(${HT_NAME} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endfunction()

homing_test(NAME core_tests
  SOURCES
    core/se3_test.cpp
    core/pinhole_camera_test.cpp
    core/camera_test.cpp
    core/cahv_camera_test.cpp
    core/camera_io_test.cpp
    core/stereo_extrinsics_test.cpp
    core/stereo_test.cpp
    core/robust_test.cpp
    core/image_test.cpp
    core/scheduler_test.cpp
    core/pose_perturbation_test.cpp
    core/calibration_error_test.cpp
  LIBS homing::core opencv_calib3d opencv_imgcodecs mrcal)

homing_test(NAME models_tests
  SOURCES models/cao_io_test.cpp models/mesh_test.cpp models/ray_scene_test.cpp models/satellite_test.cpp
          models/mesh_edges_test.cpp models/satellite_generator_test.cpp
          models/segment_grid_test.cpp
  LIBS homing::models)

homing_test(NAME sim_tests
  SOURCES sim/renderer_test.cpp sim/rover_world_test.cpp sim/sensor_test.cpp sim/procedural_texture_test.cpp
  LIBS homing::sim)
# procedural_texture_test checks a private sim header (the renderer's noise) white-box.
target_include_directories(sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)

homing_test(NAME tracker_tests
  SOURCES tracker/edge_tracker_test.cpp tracker/illumination_monitor_test.cpp tracker/modality_test.cpp tracker/target_test.cpp
          tracker/acquisition_test.cpp tracker/visual_odometry_test.cpp tracker/patch_match_test.cpp
          tracker/rbf_tracker_test.cpp tracker/silhouette_test.cpp tracker/registered_modality_test.cpp
          tracker/reacquisition_test.cpp tracker/outline_test.cpp tracker/mesh_mask_test.cpp
          tracker/truncated_distance_test.cpp
          modalities/fiducials/fiducial_modality.cpp
  LIBS homing::tracker homing::sim opencv_imgcodecs)
target_include_directories(tracker_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/modalities/fiducials)

homing_test(NAME bench_tests
  SOURCES bench/start_check_bench_test.cpp bench/mesh_bench_test.cpp
  LIBS homing::bench nlohmann_json::nlohmann_json)

homing_test(NAME arm_tests
  SOURCES arm/arm_test.cpp
  LIBS homing::arm)

homing_test(NAME servo_tests
  SOURCES servo/servo_test.cpp servo/feature_jacobian_test.cpp
  LIBS homing::servo)

homing_test(NAME scenario_tests
  SOURCES scenarios/point_approach_test.cpp scenarios/cli_test.cpp scenarios/open_loop_test.cpp
          scenarios/translation_sweep_test.cpp scenarios/sequence_test.cpp scenarios/closed_loop_test.cpp
          scenarios/rover_test.cpp scenarios/rover_slopes_test.cpp
          scenarios/rover_drive_test.cpp scenarios/rover_images_test.cpp scenarios/real_stereo_test.cpp
          scenarios/target_test.cpp
          scenarios/nn_drive_test.cpp scenarios/campaign_test.cpp
          scenarios/bad_input_test.cpp scenarios/run_report_test.cpp scenarios/tracking_summary_test.cpp
  LIBS homing::scenarios homing::campaign homing::app opencv_imgcodecs opencv_calib3d)
add_dependencies(scenario_tests homing)
target_compile_definitions(scenario_tests PRIVATE HOMING_CLI="$<TARGET_FILE:homing>")
if(HOMING_WITH_VISP)
  target_compile_definitions(scenario_tests PRIVATE HOMING_HAVE_EDGE_BENCH=1)
endif()

if(HOMING_WITH_VISP)
  # Oracle tests: homing compared with ViSP in the same process, through the one
  # adapter (visp/, C++17; only std and Eigen types cross it).
  homing_test(NAME oracle_tests
    SOURCES oracle/robust_oracle_test.cpp oracle/camera_oracle_test.cpp oracle/cao_oracle_test.cpp
            oracle/mbt_cube_oracle_test.cpp oracle/arm_oracle_test.cpp oracle/servo_oracle_test.cpp
            oracle/template_tracker_oracle_test.cpp
    LIBS homing::core homing::models homing::tracker homing::arm homing::servo homing::visp opencv_imgcodecs opencv_imgproc)
  target_compile_definitions(oracle_tests PRIVATE VISP_IMAGES_DIR="/usr/share/visp-images-data/ViSP-images")
endif()

# The installed package: a small outside program built with find_package(homing).
# The consumer gets this build's compiler and linker flags (the sanitizers in the asan preset).
add_test(NAME package.find_package_and_link
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}" ${CMAKE_BUILD_TYPE})
set_tests_properties(package.find_package_and_link PROPERTIES TIMEOUT 600)

# a campaign as a Slurm job array on a one-node cluster on this machine, merged,
# equal to a local run (skipped, with the reason, where Slurm cannot start).
add_test(NAME slurm_campaign
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_campaign_test.sh $<TARGET_FILE:homing> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_campaign PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)

# One range per field: the readers' table agrees with each configuration's Validate().
add_test(NAME docs.one_range_per_field COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_ranges.py
                                               ${PROJECT_SOURCE_DIR})
# docs/scenario_schema.md is generated from `homing run --print-defaults`: it must be current.
add_test(NAME docs.scenario_schema
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/scenario_schema.py $<TARGET_FILE:homing>
                 --check ${PROJECT_SOURCE_DIR}/docs/scenario_schema.md)
