# sinter_thermal: property tables, bed conductivity models and the 1-D
# window + powder heat-conduction column (CVODE), the 3D finite-volume solver
# (PETSc DMDA + KSP, CVODE on the PETSc N_Vector) and the lamp irradiance map.
add_library(sinter_thermal STATIC
  src/piecewise_linear.cpp
  src/effective_conductivity.cpp
  src/lamp_source.cpp
  src/face_exchange.cpp
  src/sundials_handles.cpp
  src/column1d.cpp
  src/petsc_handles.cpp
  src/petsc_session.cpp
  src/sundials_embedded_solver.cpp
  src/lamp_irradiance_map.cpp
  src/fv3d_solver.cpp
)
add_library(sinter::thermal ALIAS sinter_thermal)

target_include_directories(sinter_thermal
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(sinter_thermal PUBLIC cxx_std_20)

# The public headers do not expose SUNDIALS: link it privately (CMake still
# propagates it as a link-only dependency of the static library).
target_link_libraries(sinter_thermal
  PRIVATE
    SUNDIALS::cvode_shared
    SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixband_shared
    SUNDIALS::sunlinsolband_shared
    SUNDIALS::nvecpetsc_shared
    PkgConfig::PETSC
    MPI::MPI_CXX
    sinter_warnings)
