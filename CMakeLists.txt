cmake_minimum_required(VERSION 3.25)
project(sinter VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Coupled granular-thermal sintering simulator for powder-based additive manufacturing")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})  # ./build/sinter

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ASan/UBSan: cmake -S . -B build-asan -DSINTER_SANITIZE=ON ; the test suite runs clean under it.
option(SINTER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SINTER_BUILD_TESTS "Build the test suite" ON)

add_library(sinter_warnings INTERFACE)
target_compile_options(sinter_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast
                       -Wno-missing-field-initializers -Wno-restrict)
if(SINTER_SANITIZE)
  # -O1, ASan's recommended level, and line tables only (-g1) are enough for symbolised reports; they halve
  # the sanitizer build's code generation, which dominated CI's time (dem_command.cpp: 78 s at -O2 -g1, 42 s
  # at -O1). They come after the build type's flags, so they win.
  add_compile_options(-O1 -g1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

add_subdirectory(granular)
add_subdirectory(thermal)
add_subdirectory(sintering)
add_subdirectory(coupling)
add_subdirectory(src)

if(SINTER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
