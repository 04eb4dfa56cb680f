# The `homing` command-line tool: the only place that sees every library (scenarios,
# campaigns, benchmarks); no library includes it. Its reports (report.md, the plots, the
# terminal summary), `homing gallery` and `homing models` are the library homing::app in
# src/, which the tests link too.
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(homing_app STATIC ${app_sources})
target_include_directories(homing_app PUBLIC src)
target_link_libraries(homing_app PUBLIC homing::campaign homing::scenarios homing::fixtures nlohmann_json::nlohmann_json
                      PRIVATE homing_warnings)
set_target_properties(homing_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(homing::app ALIAS homing_app)
homing_speed_up(homing_app PCH homing_pch_library)

add_executable(homing main.cpp progress_line.cpp)
# The plot scripts a run calls for its PNGs (HOMING_SCRIPTS overrides it at run time).
target_compile_definitions(homing PRIVATE HOMING_VERSION="${PROJECT_VERSION}"
                                          HOMING_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(homing PRIVATE homing::app homing::campaign homing::scenarios homing::bench CLI11::CLI11 TBB::tbb
                      homing_warnings)
homing_speed_up(homing)
install(TARGETS homing RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
