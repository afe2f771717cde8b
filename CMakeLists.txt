# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(polyvol VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(POLYVOL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(POLYVOL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(POLYVOL_BUILD_EXAMPLES "Build the examples" ON)
option(POLYVOL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(POLYVOL_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see fuzz/run.sh)" OFF)
option(POLYVOL_BUILD_PYTHON "Build the Python module (python/; off under POLYVOL_SANITIZE)" ON)
# The static libraries link into the Python extension module, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(glm REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings for our own targets only.
add_library(polyvol_warnings INTERFACE)
target_compile_options(polyvol_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion)
if(POLYVOL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(POLYVOL_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "POLYVOL_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage for libFuzzer in all our code; the fuzz targets add the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Found once here so that every module (mesh/ builds faces in parallel, decimate/, render/,
# convert/) and every program linking their static libraries sees the same TBB targets.
find_package(TBB REQUIRED)

add_subdirectory(mesh)
add_subdirectory(convert)
add_subdirectory(render)
add_subdirectory(decimate)
add_subdirectory(pipeline)
add_subdirectory(viewer)

add_subdirectory(cli)
if(POLYVOL_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Before the examples: the test suite runs each of them.
if(POLYVOL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(POLYVOL_BUILD_EXAMPLES OR POLYVOL_BUILD_TESTS)
  add_subdirectory(examples)
endif()
if(POLYVOL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(POLYVOL_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(POLYVOL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
