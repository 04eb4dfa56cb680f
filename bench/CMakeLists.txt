# Benchmarks: each measures its peer in the same process. Run by `homing bench NAME`.
add_library(homing_bench STATIC src/render_bench.cpp src/closedloop_bench.cpp src/vtt_bench.cpp src/vo_bench.cpp
  src/rbf_bench.cpp src/start_check_bench.cpp src/mesh_bench.cpp)
target_include_directories(homing_bench PUBLIC include)
find_package(TBB REQUIRED)
target_link_libraries(homing_bench PUBLIC homing::sim PRIVATE TBB::tbb homing::rendezvous_kinds homing::rover_kinds homing::tracker homing_warnings nlohmann_json::nlohmann_json
  opencv_video opencv_calib3d opencv_tracking fmt::fmt)
add_library(homing::bench ALIAS homing_bench)
# Position independent like the other libraries, so it shares their precompiled header.
set_target_properties(homing_bench PROPERTIES POSITION_INDEPENDENT_CODE ON)
homing_speed_up(homing_bench PCH homing_pch_library)

if(HOMING_WITH_VISP)
  # The edge benchmark: homing's tracker against the ViSP peer on the same frames.
  target_sources(homing_bench PRIVATE src/edge_bench.cpp src/visp_peers.cpp)
  target_link_libraries(homing_bench PRIVATE homing::fixtures homing::tracker homing::visp fmt::fmt)
  target_compile_definitions(homing_bench PUBLIC HOMING_HAVE_EDGE_BENCH=1)
endif()
