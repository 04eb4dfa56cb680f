find_package(assimp 5.2 REQUIRED)
find_package(embree 3 REQUIRED)
homing_library(NAME models
  SOURCES
    src/cao_io.cpp
    src/face_mesh.cpp
    src/line_model.cpp
    src/mesh.cpp
    src/mesh_detail.cpp
    src/mesh_edges.cpp
    src/mesh_io.cpp
    src/ray_scene.cpp
    src/mesh_primitives.cpp
    src/relay_satellite.cpp
    src/satellite.cpp
    src/satellite_generator.cpp
    src/space_scaling.cpp
    src/terrain.cpp
  DEPS homing::core
  PRIVATE_DEPS assimp::assimp embree fmt::fmt)
