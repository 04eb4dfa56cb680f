# The `homing` command-line tool: the only place that sees every library (scenarios,
# benchmarks); no library includes it.
find_package(CLI11 REQUIRED)
add_executable(homing main.cpp)
target_compile_definitions(homing PRIVATE HOMING_VERSION="${PROJECT_VERSION}")
target_link_libraries(homing PRIVATE homing::scenarios homing::bench CLI11::CLI11 homing_warnings)
install(TARGETS homing RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
