# homing_library(NAME <folder> SOURCES ... DEPS ... PRIVATE_DEPS ...)
# One static library per top-level folder, homing::<folder> in the tree and, installed,
# in the exported CMake package (find_package(homing); cmake/HomingPackage.cmake).
include(GNUInstallDirs)
set(HOMING_WARNING_FLAGS -Wall -Wextra -Werror)

function(homing_library)
  cmake_parse_arguments(HL "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS;INCLUDE_DIRS" ${ARGN})
  set(target homing_${HL_NAME})
  add_library(${target} STATIC ${HL_SOURCES})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Warnings are errors on homing's own code only (third-party headers are SYSTEM).
  target_compile_options(${target} PRIVATE ${HOMING_WARNING_FLAGS})
  target_link_libraries(${target} PUBLIC ${HL_DEPS} PRIVATE ${HL_PRIVATE_DEPS})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${HL_NAME} POSITION_INDEPENDENT_CODE ON)
  add_library(homing::${HL_NAME} ALIAS ${target})
  homing_speed_up(${target} PCH homing_pch_library)
  install(TARGETS ${target} EXPORT homingTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # More public header folders (a kinds library's one per kind, `<kind>/include`).
  foreach(dir ${HL_INCLUDE_DIRS})
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${dir}>)
    install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endforeach()
endfunction()
