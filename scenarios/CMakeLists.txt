# scenarios/: the scenario files users run (rendezvous/, closed_loop/, rover/, sequences/,
# campaigns/) and the libraries that run them, bottom to top: the fixtures (worlds, rigs,
# targets), reading scenario files, the one frame loop and its recorder, the rendezvous and
# rover kinds (one folder per kind), the registry that finds kinds by name and reads a
# file, and the campaign engine.
find_package(TBB REQUIRED)

# A kinds library: every `<kind>/` folder's sources and its `<kind>/include` headers, plus
# the library's shared `src/`. Adding a kind is a folder here and one line in
# registry/src/kind_list.inc.
function(homing_kinds_library)
  cmake_parse_arguments(HK "" "NAME" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  file(GLOB kind_includes LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
  homing_library(NAME ${HK_NAME} SOURCES ${sources} INCLUDE_DIRS ${kind_includes}
                 DEPS ${HK_DEPS} PRIVATE_DEPS ${HK_PRIVATE_DEPS})
endfunction()

add_subdirectory(fixtures)
add_subdirectory(config)
add_subdirectory(loop)
add_subdirectory(rendezvous_kinds)
add_subdirectory(rover_kinds)
add_subdirectory(registry)
add_subdirectory(campaign_engine)
