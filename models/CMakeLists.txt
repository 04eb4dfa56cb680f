# Meshes (assimp), .cao line models and the Embree ray scene land with issue 3.
homing_library(NAME models DEPS homing::core)
