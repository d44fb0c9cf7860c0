find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_thermal
  test_piecewise_linear.cpp
  test_effective_conductivity.cpp
  test_column1d_energy.cpp
  test_column1d_analytic.cpp
  test_column1d_interface.cpp
)
target_link_libraries(test_thermal PRIVATE sinter::thermal GTest::gtest_main sinter_warnings)
gtest_discover_tests(test_thermal DISCOVERY_TIMEOUT 60)

# The 3D finite-volume solver (PETSc + CVODE): its own main starts PETSc/MPI.
add_executable(test_fv3d
  fv3d_test_main.cpp
  test_fv3d_analytic.cpp
)
target_link_libraries(test_fv3d PRIVATE sinter::thermal GTest::gtest sinter_warnings)
gtest_discover_tests(test_fv3d DISCOVERY_TIMEOUT 60)
