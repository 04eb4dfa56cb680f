# The one ViSP adapter (peer and oracle only, never part of homing's pipeline), C++17:
# ViSP 3.5's headers do not build as C++20+. Only std and Eigen types cross it.
# Used by the edge benchmark (vpMbGenericTracker) and by the oracle tests.
add_library(homing_visp STATIC src/mb_tracker.cpp src/oracle.cpp src/template_tracker.cpp)
set_target_properties(homing_visp PROPERTIES CXX_STANDARD 17)
target_include_directories(homing_visp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(homing_visp PUBLIC Eigen3::Eigen
                      PRIVATE visp_core visp_vision visp_me visp_mbt visp_klt visp_robot visp_vs visp_visual_features visp_tt
                              homing_warnings)
add_library(homing::visp ALIAS homing_visp)
homing_speed_up(homing_visp)  # C++17: no shared PCH, batched only
