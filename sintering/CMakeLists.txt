add_library(sinter_sintering STATIC
  src/viscosity.cpp
  src/surface_tension.cpp
  src/sintering_clock.cpp
  src/frenkel_neck_growth.cpp
  src/pokluda_neck_growth.cpp
  src/hopper_neck_growth.cpp
  src/densification.cpp
  src/thermal_degradation.cpp
  src/neck_growth_registry.cpp
  src/pokluda_neck_contact.cpp
  src/neck_network.cpp)
add_library(sinter::sintering ALIAS sinter_sintering)
target_include_directories(sinter_sintering PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sinter_sintering PRIVATE sinter_warnings)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(sinter_sintering PRIVATE Eigen3::Eigen)
