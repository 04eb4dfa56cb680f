find_package(TBB REQUIRED)
homing_library(NAME sim
  SOURCES
    src/lighting.cpp
    src/procedural_texture.cpp
    src/renderer.cpp
    src/rover_world.cpp
    src/sensor.cpp
    src/visible_edges.cpp
  DEPS homing::models opencv_core opencv_imgproc
  PRIVATE_DEPS TBB::tbb fmt::fmt)
# The 16-lane texture noise must equal the scalar reference bit for bit: no fused
# multiply-adds the reference does not have (its clones target AVX2 and AVX-512).
# -fopenmp-simd: its `omp simd` loops without OpenMP's runtime (or ViSP's -fopenmp).
# Without the shared precompiled header, which is built with the default -ffp-contract:
# reusing it here changed the noise's last bits (the bit-for-bit test caught it).
set_source_files_properties(src/procedural_texture.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fopenmp-simd"
                            SKIP_PRECOMPILE_HEADERS ON)
set_source_files_properties(src/renderer.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd")
