# Benchmarks: each measures its peer in the same process. Run by `homing bench NAME`.
add_library(homing_bench STATIC src/render_bench.cpp src/closedloop_bench.cpp)
target_include_directories(homing_bench PUBLIC include)
target_link_libraries(homing_bench PUBLIC homing::sim PRIVATE homing::scenarios homing_warnings nlohmann_json::nlohmann_json)
add_library(homing::bench ALIAS homing_bench)

if(HOMING_WITH_VISP)
  # The ViSP peer (vpMbGenericTracker), C++17: ViSP 3.5's headers do not build as C++20+.
  # Shared by the edge benchmark and the oracle tests; std and Eigen types cross it.
  add_library(homing_visp_peer STATIC peer/src/visp_mb_tracker.cpp)
  set_target_properties(homing_visp_peer PROPERTIES CXX_STANDARD 17)
  target_include_directories(homing_visp_peer PUBLIC peer/include)
  target_link_libraries(homing_visp_peer PUBLIC Eigen3::Eigen PRIVATE visp_core visp_me visp_mbt visp_klt
                        homing_warnings)
endif()

if(HOMING_WITH_VISP)
  # The edge benchmark: homing's tracker against the ViSP peer on the same frames.
  target_sources(homing_bench PRIVATE src/edge_bench.cpp)
  target_link_libraries(homing_bench PRIVATE homing::scenarios homing::tracker homing_visp_peer fmt::fmt)
  target_compile_definitions(homing_bench PUBLIC HOMING_HAVE_EDGE_BENCH=1)
endif()
