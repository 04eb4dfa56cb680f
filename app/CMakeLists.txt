# The `homing` command-line tool: the only place that sees every library (scenarios,
# benchmarks); no library includes it.
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
add_executable(homing main.cpp)
target_compile_definitions(homing PRIVATE HOMING_VERSION="${PROJECT_VERSION}")
target_link_libraries(homing PRIVATE homing::scenarios homing::bench CLI11::CLI11 TBB::tbb homing_warnings)
install(TARGETS homing RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
