# The `homing` command-line tool: the only place that sees every library (scenarios,
# benchmarks); no library includes it.
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
add_executable(homing main.cpp progress_line.cpp)
# The plot scripts a run calls for its PNGs (HOMING_SCRIPTS overrides it at run time).
target_compile_definitions(homing PRIVATE HOMING_VERSION="${PROJECT_VERSION}"
                                          HOMING_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(homing PRIVATE homing::scenarios homing::bench CLI11::CLI11 TBB::tbb homing_warnings)
homing_speed_up(homing)
install(TARGETS homing RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
