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
