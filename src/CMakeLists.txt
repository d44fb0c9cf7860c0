add_library(sinter_app STATIC
  scene_loader.cpp
  atomic_file.cpp
  hdf5_file.cpp
  outputs.cpp
  progress.cpp
  run_command.cpp
  sweep_command.cpp
  dem_command.cpp
  analyze_command.cpp
  deposition_library.cpp
  deposition_library_command.cpp)
target_include_directories(sinter_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinter_app PUBLIC sinter::coupling tomlplusplus::tomlplusplus fmt::fmt
                      nlohmann_json::nlohmann_json sinter_hdf5 Threads::Threads PRIVATE sinter_warnings)

add_executable(sinter main.cpp)
target_link_libraries(sinter PRIVATE sinter_app CLI11::CLI11 sinter_warnings)
