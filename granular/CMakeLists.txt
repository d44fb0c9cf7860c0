add_library(sinter_granular STATIC
  src/particle_store.cpp
  src/particle_csv.cpp
  src/contact_law.cpp
  src/dem_system.cpp
  src/dem_neighbours.cpp
  src/neighbour_list.cpp
  src/dem_forces.cpp
  src/dem_stability.cpp
  src/dem_health.cpp
  src/dem_state.cpp
  src/dem_observables.cpp
  src/thread_team.cpp
  src/insertion.cpp
  src/voronoi_packing.cpp
  src/packing_analysis.cpp
  src/packing_field.cpp
  src/triangle_mesh.cpp
  src/mesh_contact.cpp
  src/wall_motion.cpp
  src/apparatus_meshes.cpp
  src/mesh_wall.cpp
  src/move_schedule.cpp
  src/start_check.cpp
  src/compaction_law.cpp)
add_library(sinter::granular ALIAS sinter_granular)
target_include_directories(sinter_granular PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sinter_granular PUBLIC OpenMP::OpenMP_CXX PRIVATE voro::voro sinter_warnings)
# sqrt without errno, and no trapping FP exceptions assumed: the same IEEE results
# (no reassociation, no contraction), but no branch to the
# library per sqrt and selects may be speculated, so the batched contact loops vectorise.
target_compile_options(sinter_granular PRIVATE -fno-math-errno -fno-trapping-math)
# The DEM kernels are compiled for the build machine's instruction set (e.g.
# AVX-512 on the project's Zen 5 machines: 1.5x faster on the throughput bench),
# with floating-point contraction off so that the results stay bitwise those of
# the portable x86-64 build: no FMA, no reassociation, and vector sqrt/div are
# correctly rounded like the scalar ones (checked: the DEM/mesh tests and the
# throughput bench's particles_final.csv are identical with ON and OFF, on 1 and
# 2 threads). The binary then needs a CPU like the build machine's: configure
# with -DSINTER_NATIVE=OFF for a binary to copy to other machines (packaging).
option(SINTER_NATIVE "Compile granular/ with -march=native (same results; binary not portable to older CPUs)" ON)
if(SINTER_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native SINTER_HAS_MARCH_NATIVE)
  if(SINTER_HAS_MARCH_NATIVE)
    target_compile_options(sinter_granular PRIVATE -march=native -ffp-contract=off)
    # GCC 12 tunes an unknown Zen 5 as Zen 3 and vectorises the contact batch's
    # indexed loads into AVX-512 gathers, which measured 8 % slower than loads
    # and inserts on the throughput bench (same results either way).
    check_cxx_compiler_flag("-mtune-ctrl=^use_gather" SINTER_HAS_TUNE_GATHER)
    if(SINTER_HAS_TUNE_GATHER)
      target_compile_options(sinter_granular PRIVATE "-mtune-ctrl=^use_gather,^use_gather_2parts,^use_gather_4parts")
    endif()
  else()
    message(STATUS "SINTER_NATIVE: the compiler does not take -march=native; portable build")
  endif()
endif()
# The sanitizer build compiles at -O1 (top-level CMakeLists.txt); the DEM kernels keep -O2 there, since
# the suite's long DEM tests run 1.6-2x slower at -O1 and the kernels are a small part of the build.
if(SINTER_SANITIZE)
  target_compile_options(sinter_granular PRIVATE -O2)
endif()
