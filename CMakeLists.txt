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
# Off by default: the SPH pair passes carry every SIMD target and pick the CPU's best at
# run time (engine/sph/simd_target.hpp, docs/simd.md), so the default binary runs on any
# x86-64 machine. On, the rest of the code is also tuned for this machine (and may not
# run on an older one).
option(MAGCHAIN_NATIVE "Optimise for the building machine's processor (-march=native)" OFF)
if(MAGCHAIN_NATIVE)
  add_compile_options(-march=native)
  # Highway 1.0.3 refuses to compile (detect_targets.h: "best baseline should be included in
  # dynamic targets") when -march=native reaches AVX3_DL (Ice Lake, Zen 4) unless that
  # target is wanted; it is compiled then, but fluid.simd never picks it (avx512 is AVX3).
  add_compile_definitions(HWY_WANT_AVX3_DL)
endif()

# Warnings are errors for the project's own code; third-party headers are SYSTEM.
add_library(magchain_warnings INTERFACE)
# -Wno-maybe-uninitialized: GCC 12 reports false positives inside its own AVX-512
# intrinsics (avx512fintrin.h) when Eigen is compiled with -march=native.
target_compile_options(magchain_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-maybe-uninitialized
  -Werror)

# libFuzzer harnesses (tests/fuzz; scripts/fuzz.sh configures its own build folder with
# clang): every library is instrumented for coverage and built with AddressSanitizer +
# UndefinedBehaviorSanitizer; the harnesses link libFuzzer's main. Warnings stay warnings
# there: the gcc build is the one that holds them to -Werror.
option(MAGCHAIN_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
if(MAGCHAIN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MAGCHAIN_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14; Debian: clang-14, libfuzzer-14-dev)")
  endif()
  if(MAGCHAIN_SANITIZE OR MAGCHAIN_TSAN)
    message(FATAL_ERROR "MAGCHAIN_FUZZ brings its own sanitizers; do not combine it with MAGCHAIN_SANITIZE or MAGCHAIN_TSAN")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  target_compile_options(magchain_warnings INTERFACE -Wno-error)
endif()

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
# Google Highway (Debian libhwy-dev): the SIMD pair passes and their run-time dispatch.
find_package(hwy REQUIRED)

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

# The data files the program finds at run time beside its folder (render/data_dir.hpp):
# share/magchain/shaders and share/magchain/scenarios, in the build tree (for
# build/app/magchain) as in an installed prefix (for PREFIX/bin/magchain). Copied at
# configure time; an edited or added file re-runs the configuration (CONFIGURE_DEPENDS).
file(GLOB MAGCHAIN_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert
  ${PROJECT_SOURCE_DIR}/shaders/*.frag)
file(GLOB MAGCHAIN_SCENARIO_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/scenarios/*.toml)
foreach(f ${MAGCHAIN_SHADER_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${PROJECT_BINARY_DIR}/share/magchain/shaders/${name} COPYONLY)
endforeach()
foreach(f ${MAGCHAIN_SCENARIO_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${PROJECT_BINARY_DIR}/share/magchain/scenarios/${name} COPYONLY)
endforeach()

# Installation (docs/install.md): the program, its shaders and the scenario library. The
# program finds them relative to itself, so the prefix can be moved or copied.
include(GNUInstallDirs)
# `make install` and cpack install what is built and do not first build every target
# (the benchmarks among them): build the program first (scripts/build.sh).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)
install(TARGETS magchain RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${MAGCHAIN_SHADER_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/magchain/shaders)
install(FILES ${MAGCHAIN_SCENARIO_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/magchain/scenarios)
# CPack: `cpack -G DEB` and `cpack -G TGZ` in the build folder.
set(CPACK_PACKAGE_NAME magchain)
set(CPACK_PACKAGE_VENDOR "magchain")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Chains of superparamagnetic beads in a rotating magnetic field (bead-level and SPH)")
set(CPACK_PACKAGE_CONTACT "magchain developers <magchain@localhost>")
set(CPACK_GENERATOR "DEB;TGZ")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# dpkg-shlibdeps (Debian package dpkg-dev) writes Depends from the linked libraries.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)

if(MAGCHAIN_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MAGCHAIN_BENCH)
  add_subdirectory(bench)
endif()
if(MAGCHAIN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
