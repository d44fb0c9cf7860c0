add_library(sinter_granular STATIC
  src/particle_store.cpp
  src/particle_csv.cpp
  src/contact_law.cpp
  src/dem_system.cpp
  src/insertion.cpp
  src/voronoi_packing.cpp
  src/packing_analysis.cpp
  src/packing_field.cpp
  src/triangle_mesh.cpp
  src/mesh_contact.cpp
  src/wall_motion.cpp
  src/apparatus_meshes.cpp
  src/mesh_wall.cpp
  src/move_schedule.cpp)
add_library(sinter::granular ALIAS sinter_granular)
target_include_directories(sinter_granular PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sinter_granular PUBLIC OpenMP::OpenMP_CXX PRIVATE voro::voro sinter_warnings)
# sqrt without errno, and no trapping FP exceptions assumed: the same IEEE results
# (no reassociation, no contraction), but no branch to the
# library per sqrt and selects may be speculated, so the batched contact loops vectorise.
target_compile_options(sinter_granular PRIVATE -fno-math-errno -fno-trapping-math)
# Opt-in: the DEM kernels compiled for the build machine's instruction set
# (e.g. AVX-512), with floating-point contraction off so that the results stay
# bitwise those of the default x86-64 build (checked on the throughput bench);
# the binary is not portable to older CPUs.
option(SINTER_NATIVE "Compile granular/ with -march=native (not portable; same results)" OFF)
if(SINTER_NATIVE)
  target_compile_options(sinter_granular PRIVATE -march=native -ffp-contract=off)
endif()
