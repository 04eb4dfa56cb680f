# Build time on a 2-core machine (test/README.md has each stage's measured time). Most of a
# translation unit's time is the third-party headers (Eigen, OpenCV, fmt, nlohmann-json,
# yaml-cpp) and the templates they instantiate, so:
# - precompiled headers: the headers parsed once per build, not once per source file;
# - unity builds: a library's sources compiled a few at a time in one translation unit, so each
#   Eigen and OpenCV template is instantiated once per batch;
# - ccache, when it is installed, for repeated builds.
# Each is an option, so a build without them (HOMING_PCH=OFF, HOMING_UNITY=OFF) checks that
# every source still includes what it uses.
option(HOMING_PCH "Precompile the third-party headers every target includes" ON)
option(HOMING_UNITY "Compile each library's sources in batches (unity build)" ON)
set(HOMING_UNITY_BATCH 6 CACHE STRING "Sources per unity translation unit")

find_program(HOMING_CCACHE ccache)
if(HOMING_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # Precompiled headers are only cacheable with this sloppiness (ccache's manual,
  # "Precompiled headers").
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${HOMING_CCACHE})
endif()

# The headers every C++23 target shares. The list is the same for libraries and executables;
# only position independence may differ (GCC's manual asks that -f options match between the
# build of a PCH and its use; -Winvalid-pch below makes a refused one an error).
set(HOMING_PCH_HEADERS
    <algorithm> <array> <chrono> <cmath> <cstdint> <expected> <filesystem> <fstream> <functional>
    <limits> <map> <memory> <numbers> <optional> <random> <span> <sstream> <string> <string_view>
    <utility> <variant> <vector>
    <Eigen/Dense> <opencv2/core.hpp> <opencv2/imgproc.hpp> <fmt/format.h> <nlohmann/json.hpp>
    <yaml-cpp/yaml.h>)

add_library(homing_pch_deps INTERFACE)
target_link_libraries(homing_pch_deps INTERFACE Eigen3::Eigen opencv_core opencv_imgproc fmt::fmt
                      nlohmann_json::nlohmann_json yaml-cpp OpenMP::OpenMP_CXX)

# homing_pch_source(NAME <target> [PIC] [HEADERS ...] [DEPS ...]): an object library that only
# builds a precompiled header for others to reuse (target_precompile_headers REUSE_FROM).
function(homing_pch_source)
  cmake_parse_arguments(HP "PIC" "NAME" "HEADERS;DEPS" ${ARGN})
  set(stub ${CMAKE_BINARY_DIR}/pch/${HP_NAME}.cpp)
  # Written only when it changes, so a re-configure does not rebuild the PCH.
  file(CONFIGURE OUTPUT ${stub} CONTENT "// Only here to give the precompiled header a target.\n")
  add_library(${HP_NAME} OBJECT ${stub})
  target_link_libraries(${HP_NAME} PRIVATE homing_pch_deps ${HP_DEPS})
  target_compile_options(${HP_NAME} PRIVATE ${HOMING_WARNING_FLAGS} -Winvalid-pch)
  target_precompile_headers(${HP_NAME} PRIVATE ${HOMING_PCH_HEADERS} ${HP_HEADERS})
  if(HP_PIC)
    set_target_properties(${HP_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endfunction()

if(HOMING_PCH)
  homing_pch_source(NAME homing_pch_library PIC)
endif()

# homing_speed_up(<target> [PCH <pch target>]): reuse that PCH (C++23 targets only) and batch
# the target's sources. -Winvalid-pch turns a PCH that GCC cannot use (other flags) into an
# error, not a silently slower build.
function(homing_speed_up target)
  cmake_parse_arguments(HS "" "PCH" "" ${ARGN})
  if(HOMING_PCH AND HS_PCH)
    target_precompile_headers(${target} REUSE_FROM ${HS_PCH})
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:homing_pch_deps>)
    target_compile_options(${target} PRIVATE -Winvalid-pch)
  endif()
  if(HOMING_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${HOMING_UNITY_BATCH})
  endif()
endfunction()
