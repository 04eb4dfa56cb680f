# Benchmarks: each measures its peer in the same process. Run by `homing bench NAME`.
add_library(homing_bench STATIC src/render_bench.cpp)
target_include_directories(homing_bench PUBLIC include)
target_link_libraries(homing_bench PUBLIC homing::sim PRIVATE homing_warnings nlohmann_json::nlohmann_json)
add_library(homing::bench ALIAS homing_bench)
