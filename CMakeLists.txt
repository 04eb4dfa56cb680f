cmake_minimum_required(VERSION 3.25)
project(homing VERSION 0.1.0 DESCRIPTION "Vision navigation and visual servoing for targeted approaches"
        LANGUAGES C CXX)

# ---- Dependencies (Debian bookworm packages; see README "Dependencies") ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d video videoio)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)

option(HOMING_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HOMING_WITH_VISP "Build the ViSP peer/oracle adapters (tests and benchmarks)" ON)

if(HOMING_WITH_VISP)
  # ViSP is the peer and oracle only. Its config resets CMAKE_CXX_STANDARD (to 17),
  # so the project standard is set again right after it.
  find_package(VISP 3.5 REQUIRED COMPONENTS visp_core visp_vision visp_vs visp_robot visp_mbt visp_me visp_klt visp_visual_features visp_tt)
endif()

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# ViSP's config also adds -fopenmp globally, which turns on Eigen's OpenMP matrix
# products. Inside homing's own TBB parallelism (the renderer, the rover kind's
# target runs) they oversubscribe the cores and their threads spin: a rover affine stage
# took 1.3 s instead of 20 ms. homing parallelises above Eigen, so Eigen stays serial.
add_compile_definitions(EIGEN_DONT_PARALLELIZE)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Warnings are errors on homing's own targets only (third-party headers are SYSTEM).
add_library(homing_warnings INTERFACE)
target_compile_options(homing_warnings INTERFACE -Wall -Wextra -Werror)

include(cmake/HomingLibrary.cmake)
include(cmake/HomingBuildSpeed.cmake)

add_subdirectory(core)
add_subdirectory(models)
add_subdirectory(sim)
add_subdirectory(tracker)
add_subdirectory(servo)
add_subdirectory(arm)
add_subdirectory(scenarios)
if(HOMING_WITH_VISP)
  add_subdirectory(visp)
endif()
add_subdirectory(bench)
add_subdirectory(app)
include(cmake/HomingPackage.cmake)

if(HOMING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
