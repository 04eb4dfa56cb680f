# libFuzzer targets for homing's readers of user input: .cao line models,
# scenario YAML (the reading layer every scenario kind parses through), camera files
# and pose files. A standalone project built with clang 16 (Debian's clang-16 and
# libclang-rt-16-dev): clang 14 cannot compile libstdc++ 12's std::expected (it lacks
# P0848's conditionally trivial special members), and libstdc++ gates <expected> on a
# __cpp_concepts value clang 16 does implement but does not announce, hence the define.
# Only the sources the readers need are compiled (core, the line model, yaml_fields).
#   cmake -S test/fuzz -B build-fuzz -G Ninja && cmake --build build-fuzz
#   build-fuzz/cao_fuzz test/fuzz/corpus/cao -max_total_time=60
cmake_minimum_required(VERSION 3.25)
project(homing_fuzz CXX)
set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(HOMING_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)

add_compile_options(-D__cpp_concepts=202002L -Wno-macro-redefined -g -O1
                    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
add_link_options(-fsanitize=fuzzer,address,undefined)

file(GLOB CORE_SOURCES ${HOMING_ROOT}/core/src/*.cpp)
add_library(fuzz_readers STATIC ${CORE_SOURCES} ${HOMING_ROOT}/models/src/line_model.cpp
            ${HOMING_ROOT}/models/src/cao_io.cpp ${HOMING_ROOT}/scenarios/config/src/yaml_fields.cpp
            ${HOMING_ROOT}/scenarios/config/src/field_ranges.cpp)
target_include_directories(fuzz_readers PUBLIC ${HOMING_ROOT}/core/include ${HOMING_ROOT}/models/include
                           ${HOMING_ROOT}/scenarios/config/include)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
target_link_libraries(fuzz_readers PUBLIC Eigen3::Eigen opencv_core opencv_imgproc yaml-cpp fmt::fmt pugixml)

foreach(target cao_fuzz scenario_yaml_fuzz camera_fuzz pose_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE fuzz_readers)
endforeach()
