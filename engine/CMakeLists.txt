# The physics library: Eigen, OpenMP, and zstd + zlib for its state stream. No pixels,
# no files beyond its own state I/O.
file(GLOB MAGCHAIN_ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/models/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/hydro/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sph/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(magchain_engine STATIC ${MAGCHAIN_ENGINE_SOURCES})
magchain_precompile(magchain_engine)
target_include_directories(magchain_engine PUBLIC ${PROJECT_SOURCE_DIR})
# sqrt and friends need not set errno, and nothing reads the floating-point exception
# flags: lets them inline, and branches around conversions be made branch-free and
# vectorised (results unchanged).
target_compile_options(magchain_engine PRIVATE -fno-math-errno -fno-trapping-math)
# The state stream (engine/io): zstd frames, CRC-32 of zlib for the index and footer.
target_link_libraries(magchain_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE zstd::libzstd_shared ZLIB::ZLIB hwy::hwy magchain_warnings)
# Highway: every target of the architecture is compiled into the pair passes, the
# portable one (EMU128, fluid.simd = "scalar") included even when the baseline is higher
# (MAGCHAIN_NATIVE); SSSE3 is left out (SSE4 supersedes it on every CPU that has it).
# The same definitions in every file, so that all agree on the list of targets.
target_compile_definitions(magchain_engine PRIVATE HWY_COMPILE_ALL_ATTAINABLE
  HWY_DISABLED_TARGETS=HWY_SSSE3)
# The list's distance filter keeps the same candidates on every target only if no
# target fuses its multiply-adds (engine/sph/neighbour_list.cpp, CompactWithin). Without
# the precompiled header, whose Highway code would keep the contraction of its build.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sph/neighbour_list.cpp PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off SKIP_PRECOMPILE_HEADERS ON)
# The exact and brute-force solutions the tests and benchmarks check the engine against.
add_subdirectory(reference)
