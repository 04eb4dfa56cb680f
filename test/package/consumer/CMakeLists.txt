# A user's program built against the installed homing package (test/package/run.sh).
cmake_minimum_required(VERSION 3.25)
project(homing_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(homing REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE homing::tracker homing::sim)
