add_library(sinter_app STATIC
  scene_loader.cpp
  outputs.cpp
  column_outputs.cpp
  progress.cpp
  run_command.cpp
  sweep_command.cpp
  dem_command.cpp
  analyze_command.cpp
  xct_command.cpp
  option_numbers.cpp
  deposition_library.cpp
  deposition_library_command.cpp
  dem_layer_store.cpp)
target_include_directories(sinter_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinter_app PUBLIC sinter::coupling tomlplusplus::tomlplusplus fmt::fmt
                      nlohmann_json::nlohmann_json Threads::Threads PRIVATE sinter_warnings)

add_executable(sinter main.cpp)
target_link_libraries(sinter PRIVATE sinter_app CLI11::CLI11 sinter_warnings)

# The sanitizer build compiles the command-line wiring at -O0: it reads scenes and writes outputs, the work is
# in the libraries, and -O0 cuts this directory's share of that build (main.cpp, all CLI11: 20 s at -O1, 15 s
# at -O0 under ASan).
if(SINTER_SANITIZE)
  target_compile_options(sinter_app PRIVATE -O0)
  target_compile_options(sinter PRIVATE -O0)
endif()
