# The installed CMake package: find_package(homing) gives homing::core, homing::models,
# homing::sim, homing::tracker, homing::servo, homing::arm, the scenario libraries
# (homing::fixtures, scenario_config, loop, rendezvous_kinds, rover_kinds, scenarios,
# campaign), each
# carrying its dependencies (OpenMP included: ViSP's config compiles everything with it).
include(CMakePackageConfigHelpers)
install(EXPORT homingTargets NAMESPACE homing:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/homing)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/homingConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/homingConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/homing)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/homingConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/homingConfig.cmake ${PROJECT_BINARY_DIR}/homingConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/homing)
