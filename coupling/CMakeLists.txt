# zlib (Debian zlib1g-dev, which HDF5 needs anyway): the checkpoints' CRC-32.
find_package(ZLIB REQUIRED)
add_library(sinter_coupling STATIC
  src/parameters.cpp
  src/atomic_file.cpp
  src/checkpoint_file.cpp
  src/output_lock.cpp
  src/hdf5_file.cpp
  src/schema.cpp
  src/build_state.cpp
  src/material_library.cpp
  src/viscosity_models.cpp
  src/builtin_models.cpp
  src/build.cpp
  src/dem_scene.cpp
  src/dem_layer.cpp
  src/dem_outputs.cpp
  src/dem_checkpoint.cpp
  src/dem_run.cpp
  src/particle_column.cpp
  src/column_state.cpp
  src/models/uniform_deposition.cpp
  src/models/dem_deposition.cpp
  src/models/library_deposition.cpp
  src/models/platform_compression.cpp
  src/models/kawakita_compression.cpp
  src/models/thermal_common.cpp
  src/models/column1d_thermal.cpp
  src/models/column_coarsening.cpp
  src/models/oven_thermal.cpp
  src/models/fv3d_thermal.cpp
  src/models/viscous_sintering.cpp
  src/models/platform_rise.cpp
  src/xct/voxel_image.cpp
  src/xct/voxelise.cpp
  src/xct/imaging_model.cpp
  src/xct/threshold.cpp
  src/xct/slice_fraction.cpp
  src/xct/chord_length.cpp
  src/xct/lognormal_fit.cpp
  src/xct/local_thickness.cpp
  src/xct/xct_run.cpp)
add_library(sinter::coupling ALIAS sinter_coupling)
target_include_directories(sinter_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sinter_coupling PUBLIC sinter::thermal sinter::sintering sinter::granular sinter_hdf5
                      nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE sinter_warnings ZLIB::ZLIB)
