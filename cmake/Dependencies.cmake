# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them).
# Nothing is downloaded at configure or build time.
find_package(PkgConfig REQUIRED)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(SUNDIALS 6 REQUIRED CONFIG)
# The 3D heat solver integrates on SUNDIALS' PETSc N_Vector: require it now, not when it is first used.
foreach(t SUNDIALS::cvode_shared SUNDIALS::nvecpetsc_shared SUNDIALS::sunlinsolband_shared)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "SUNDIALS was found but lacks ${t}; install libsundials-dev (Debian 12)")
  endif()
endforeach()
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# voro++ (Debian ships headers + a shared library, no CMake config).
find_path(VORO_INCLUDE_DIR voro++.hh PATH_SUFFIXES voro++ REQUIRED)
find_library(VORO_LIBRARY voro++ REQUIRED)
add_library(voro::voro UNKNOWN IMPORTED)
set_target_properties(voro::voro PROPERTIES IMPORTED_LOCATION "${VORO_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${VORO_INCLUDE_DIR}")

add_library(sinter_hdf5 INTERFACE)
target_include_directories(sinter_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(sinter_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(sinter_hdf5 INTERFACE ${HDF5_DEFINITIONS})
