cmake_minimum_required(VERSION 3.25)
project(magchain VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAGCHAIN_TESTS "Build the test suite" ON)
option(MAGCHAIN_BENCH "Build the benchmarks" ON)
option(MAGCHAIN_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(MAGCHAIN_TSAN "Build with ThreadSanitizer (scripts/test.sh: the pipeline tests)" OFF)
option(MAGCHAIN_NATIVE "Optimise for the building machine's processor (-march=native)" ON)
if(MAGCHAIN_NATIVE)
  add_compile_options(-march=native)
endif()

# Warnings are errors for the project's own code; third-party headers are SYSTEM.
add_library(magchain_warnings INTERFACE)
# -Wno-maybe-uninitialized: GCC 12 reports false positives inside its own AVX-512
# intrinsics (avx512fintrin.h) when Eigen is compiled with -march=native.
target_compile_options(magchain_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-maybe-uninitialized
  -Werror)

if(MAGCHAIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MAGCHAIN_TSAN)
  if(MAGCHAIN_SANITIZE)
    message(FATAL_ERROR "MAGCHAIN_TSAN and MAGCHAIN_SANITIZE cannot be combined (ThreadSanitizer excludes AddressSanitizer)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Precompiled headers for the targets of several files: the standard and Eigen headers
# nearly every file includes (through engine/vec.hpp), and GoogleTest and nlohmann/json
# where the tests use them, parsed once per target instead of once per file.
# `scripts/test.sh --sanitize` builds the project three times (release, ASan, TSan);
# docs/testing.md, *Build*, gives the build times with and without.
option(MAGCHAIN_PCH "Precompile the common headers of the multi-file targets" ON)
set(MAGCHAIN_PCH_COMMON <algorithm> <cmath> <cstdint> <functional> <memory> <stdexcept> <string>
  <vector> <Eigen/Core> <Eigen/Geometry>)
function(magchain_precompile target)
  if(MAGCHAIN_PCH)
    target_precompile_headers(${target} PRIVATE ${MAGCHAIN_PCH_COMMON} ${ARGN})
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)
find_package(zstd REQUIRED)
find_package(ZLIB REQUIRED)

# MPI for distributed sweeps (app/sweep_mpi.hpp): on when an MPI (Debian: libopenmpi-dev) is
# found; -DMAGCHAIN_MPI=OFF builds without it, and then `magchain sweep` runs in one process.
option(MAGCHAIN_MPI "Distribute `magchain sweep` over MPI ranks when an MPI is found" ON)
set(MAGCHAIN_HAVE_MPI OFF)
if(MAGCHAIN_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(MAGCHAIN_HAVE_MPI ON)
  else()
    message(WARNING "MAGCHAIN_MPI: no MPI found (install libopenmpi-dev); sweeps run in one process")
  endif()
endif()

add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(app)

if(MAGCHAIN_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MAGCHAIN_BENCH)
  add_subdirectory(bench)
endif()
