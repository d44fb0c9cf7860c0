find_package(GTest REQUIRED)
include(GoogleTest)
# Debian's interpreter: the CLI tests use its python3-h5py and python3-numpy.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_subdirectory(thermal)
# The input fuzzer: ctest's fuzz.inputs (tests/fuzz/CMakeLists.txt, docs/fuzzing.md).
add_subdirectory(fuzz)

add_executable(test_unit
  unit/test_sintering.cpp
  unit/test_sintering_models.cpp
  unit/test_degradation.cpp
  unit/test_material_sources.cpp
  unit/test_hopper.cpp
  unit/test_voronoi.cpp
  unit/test_insertion.cpp
  unit/test_packing_field.cpp
  unit/test_dem_deposition.cpp
  unit/test_mesh.cpp
  unit/test_mesh_dem.cpp
  unit/test_granular.cpp
  unit/test_pipeline.cpp
  unit/test_scene_loader.cpp
  unit/test_outputs.cpp
  unit/test_xct.cpp
  unit/test_neck_network.cpp
  unit/test_particle_column.cpp
  unit/test_compaction_law.cpp
  unit/test_column_coarsening.cpp)
target_link_libraries(test_unit PRIVATE sinter_app GTest::gtest_main)
target_compile_definitions(test_unit PRIVATE SINTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Tests labelled `long` run in the Release stage of scripts/test.sh only (under the sanitizers their code runs
# in shorter tests): the DEM hand-off's multi-run tests here, DemCohesion's 400-sphere pours, cli.cases, and
# the deposition and peer runs below.
set(long_unit_tests "DemDeposition.OneDemRunServesEveryBuildOfTheSameSceneAndRegion:DemDeposition.EveryLayerRerunsTheDemWithTheSeedOffsetByTheLayer")
gtest_discover_tests(test_unit DISCOVERY_TIMEOUT 60 TEST_FILTER "-${long_unit_tests}")
gtest_discover_tests(test_unit DISCOVERY_TIMEOUT 60 TEST_FILTER "${long_unit_tests}" PROPERTIES LABELS long)

# End-to-end checks of the sinter program (exit codes, outputs, kill/resume, gold files).
set(SINTER_EXE $<TARGET_FILE:sinter>)
foreach(t bad_scenes resume sweep outputs dem dem_analysis analyze printer deposition compaction branch cases lock xct
          checkpoint_integrity column lamp_site)
  add_test(NAME cli.${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_${t}.py ${SINTER_EXE}
                   ${PROJECT_SOURCE_DIR})
endforeach()
set_tests_properties(cli.cases cli.column PROPERTIES LABELS long)
# A full disk (a tmpfs mounted for the test; skipped where it cannot be mounted).
add_test(NAME cli.disk_full
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_disk_full.py ${SINTER_EXE} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.disk_full PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Layer-count regression against tests/gold (see tests/gold/README.md).
foreach(n 01 05 15 20)
  add_test(NAME gold.layers_${n}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gold/run_gold.py ${SINTER_EXE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regression/layers_${n}.toml ${CMAKE_CURRENT_SOURCE_DIR}/gold/layers_${n}.json
                   ${CMAKE_CURRENT_BINARY_DIR}/gold_out/layers_${n} --every-layer-sinters)
endforeach()

# The shipped cases of each surviving hypothesis (docs/calibration.md) at 1, 5, 20 and 40 layers (the oven part
# is one exposure): their answers as released, every summary number under tests/gold/tolerances.toml. 40 layers
# go past the paper's 20: the docs say what happens there (docs/calibration.md, "Beyond 20 layers").
foreach(case paper_ss_ground paper_rs_ground paper_ss_linear_melt paper_rs_linear_melt)
  foreach(n 1 5 20 40)
    add_test(NAME gold.${case}_${n}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gold/run_gold.py ${SINTER_EXE}
                     ${PROJECT_SOURCE_DIR}/cases/${case}.toml ${CMAKE_CURRENT_SOURCE_DIR}/gold/${case}_${n}.json
                     ${CMAKE_CURRENT_BINARY_DIR}/gold_out/${case}_${n} --set build.layers=${n})
  endforeach()
endforeach()
foreach(case oven_known_good oven_linear_melt)
  add_test(NAME gold.${case}_1
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gold/run_gold.py ${SINTER_EXE}
                   ${PROJECT_SOURCE_DIR}/cases/${case}.toml ${CMAKE_CURRENT_SOURCE_DIR}/gold/${case}_1.json
                   ${CMAKE_CURRENT_BINARY_DIR}/gold_out/${case}_1)
endforeach()

add_test(NAME gold.checker COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gold/test_check_gold.py)

# The deposition study's validation on the CI scene: our engine against LIGGGHTS 3.8.0 (the paper's engine) on
# the same beds and walls, move by move, at +1, 0 and -1 g and kappa 1e-4 and 1e5 J/m^3
# (tests/gold/deposition_liggghts.json, bench/deposition_peer). The paper's own claims are a table in
# docs/deposition.md, not tests. Release only: under the sanitizers the runs take far longer than the suite's budget.
if(NOT SINTER_SANITIZE)
  set(dep_scene ${PROJECT_SOURCE_DIR}/cases/deposition_d6short.toml)
  set(dep_out ${CMAKE_CURRENT_BINARY_DIR}/deposition_out)
  # Per kappa, the three g-levels branch from one bed settled under +1 g, as the paper runs them (bitwise the
  # runs straight through, docs/dem.md "Branches"), and as the peer's beds were made.
  set(dep_run ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/deposition/run_variant.py ${SINTER_EXE} ${dep_scene})
  foreach(k 1e-4 1e5)
    add_test(NAME deposition.bed_k${k} COMMAND ${dep_run} ${dep_out}/bed_k${k} +1 ${k} --bed)
    set_tests_properties(deposition.bed_k${k} PROPERTIES FIXTURES_SETUP deposition_bed_k${k} TIMEOUT 900
                         LABELS "deposition;long")
    foreach(g +1 0 -1)
      add_test(NAME deposition.run_g${g}_k${k}
               COMMAND ${dep_run} ${dep_out}/g${g}_k${k} ${g} ${k} --from ${dep_out}/bed_k${k})
      set_tests_properties(deposition.run_g${g}_k${k} PROPERTIES FIXTURES_REQUIRED deposition_bed_k${k}
                           FIXTURES_SETUP deposition_g${g}_k${k} TIMEOUT 900 LABELS "deposition;long")
      add_test(NAME deposition.peer_g${g}_k${k}
               COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/deposition/check_validation.py ${dep_out}
                       g${g}_k${k})
      set_tests_properties(deposition.peer_g${g}_k${k} PROPERTIES FIXTURES_REQUIRED deposition_g${g}_k${k}
                           LABELS "deposition;long")
    endforeach()
  endforeach()
endif()

# Cohesion as LIGGGHTS 3.8.0 computes it: our cohesive 5,000-sphere settle against its recorded packing
# (bench/cohesion_peer). ~1 min in Release; Release only, as the deposition runs.
if(NOT SINTER_SANITIZE)
  add_test(NAME peer.cohesion_settle_k1e5
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/peer/cohesion_settle.py ${SINTER_EXE}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/peer_out/cohesion_k1e5 1e5)
  set_tests_properties(peer.cohesion_settle_k1e5 PROPERTIES TIMEOUT 600 LABELS "peer;long")
endif()

# docs/scenes.md is generated from the schema; it must not drift.
add_test(NAME docs.scenes_reference_is_current
         COMMAND ${CMAKE_COMMAND} -DSINTER=$<TARGET_FILE:sinter> -DDOC=${PROJECT_SOURCE_DIR}/docs/scenes.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_scenes_doc.cmake)

# DEM engine verification (granular/).
add_executable(test_dem unit/test_dem.cpp unit/test_dem_periodic.cpp unit/test_thread_team.cpp unit/test_contact_oblique.cpp)
target_link_libraries(test_dem PRIVATE sinter::granular GTest::gtest_main)
# Passive OpenMP waiting: ctest -j2 on 2 cores would otherwise spin against itself.
set(long_dem_tests "DemCohesion.CohesionMakesASettledPackingLooser:DemPeriodic.SettledBulkPackingEqualsAWalledBoxCentre")
gtest_discover_tests(test_dem DISCOVERY_TIMEOUT 60 TEST_FILTER "-${long_dem_tests}"
                     PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
gtest_discover_tests(test_dem DISCOVERY_TIMEOUT 60 TEST_FILTER "${long_dem_tests}"
                     PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE LABELS long)

# The test sources themselves compile at -O0 under the sanitizers and at -O1 in Release: they set up scenes
# and assert, the work is in the libraries (at the build type's level; granular/ at -O2 under the
# sanitizers). That cuts their share of each build by a quarter to a half (test_mesh_dem.cpp: 8.3 s at -O1,
# 4.6 s at -O0 under ASan; test_sintering_models.cpp 6.1 s at -O3, 4.5 s at -O1). Not test_dem: its tests
# drive the contact law's inline templates from the test sources (DemCohesion's settling ran 48 -> 71 s at
# -O0).
foreach(t test_unit test_thermal test_fv3d)
  if(SINTER_SANITIZE)
    target_compile_options(${t} PRIVATE -O0)
  else()
    target_compile_options(${t} PRIVATE -O1)
  endif()
endforeach()
