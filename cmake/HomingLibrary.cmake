# homing_library(NAME <folder> SOURCES ... DEPS ...)
# One library target per top-level folder, exported as homing::<folder>.
function(homing_library)
  cmake_parse_arguments(HL "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target homing_${HL_NAME})
  if(HL_SOURCES)
    add_library(${target} STATIC ${HL_SOURCES})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} PUBLIC ${HL_DEPS} PRIVATE homing_warnings ${HL_PRIVATE_DEPS})
  else()
    # A folder whose code has not landed yet: an interface target that carries its deps,
    # so dependants can already link homing::<folder>.
    add_library(${target} INTERFACE)
    target_link_libraries(${target} INTERFACE ${HL_DEPS})
  endif()
  add_library(homing::${HL_NAME} ALIAS ${target})
endfunction()
