find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_thermal
  test_piecewise_linear.cpp
  test_effective_conductivity.cpp
  test_column1d_energy.cpp
  test_column1d_analytic.cpp
  test_column1d_interface.cpp
  test_lamp_irradiance_map.cpp
)
target_link_libraries(test_thermal PRIVATE sinter::thermal GTest::gtest_main sinter_warnings)
gtest_discover_tests(test_thermal DISCOVERY_TIMEOUT 60)

# The 3D finite-volume solver (PETSc + CVODE): its own main starts PETSc/MPI.
add_executable(test_fv3d
  fv3d_test_main.cpp
  test_fv3d_analytic.cpp
  test_fv3d_mms.cpp
  test_fv3d_energy.cpp
  test_fv3d_extremes.cpp
  test_fv3d_mpi.cpp
)
target_link_libraries(test_fv3d PRIVATE sinter::thermal GTest::gtest sinter_warnings)
# LeakSanitizer is off for these processes: OpenMPI's dlopen'ed components leak at
# MPI_Finalize with stacks that end in unloaded modules, so they cannot be suppressed.
# AddressSanitizer's other checks (and UBSan) stay on.
set(FV3D_TEST_ENV "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
gtest_discover_tests(test_fv3d DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${FV3D_TEST_ENV}")
# 2 MPI ranks against the serial solve (mpirun here runs as root in containers). Without mpirun the MPI tests
# report themselves skipped (exit 77), never a 1-rank run compared with itself.
find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
if(MPIEXEC_PROGRAM)
  add_test(NAME fv3d.mpi_two_ranks
           COMMAND ${MPIEXEC_PROGRAM} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:test_fv3d>
                   --gtest_filter=Fv3dMpi.*)
else()
  add_test(NAME fv3d.mpi_two_ranks COMMAND ${CMAKE_COMMAND} -E echo "mpirun not found: skipped")
  set_tests_properties(fv3d.mpi_two_ranks PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()
set_tests_properties(fv3d.mpi_two_ranks PROPERTIES ENVIRONMENT "FV3D_EXPECT_RANKS=2;${FV3D_TEST_ENV}" TIMEOUT 120)

# bench/fv3d/run.sh drives this (not a test).
add_executable(bench_fv3d ${PROJECT_SOURCE_DIR}/bench/fv3d/bench_fv3d.cpp)
target_link_libraries(bench_fv3d PRIVATE sinter::thermal MPI::MPI_CXX sinter_warnings)

# The fv3d model in the build pipeline (energy closure; uniform lamp = column1d).
add_test(NAME fv3d.scene_pipeline
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fv3d_scene_check.py $<TARGET_FILE:sinter>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fv3d_scene)
set_tests_properties(fv3d.scene_pipeline PROPERTIES ENVIRONMENT "${FV3D_TEST_ENV}" TIMEOUT 120)

add_test(NAME fv3d.mpi_run
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fv3d_mpi_run.py $<TARGET_FILE:sinter>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fv3d_mpi_run)
set_tests_properties(fv3d.mpi_run PROPERTIES ENVIRONMENT "${FV3D_TEST_ENV}" TIMEOUT 120 SKIP_RETURN_CODE 77)
