find_package(benchmark REQUIRED)
add_executable(bench_bead_models bench_bead_models.cpp)
target_link_libraries(bench_bead_models PRIVATE magchain_engine benchmark::benchmark magchain_warnings)

add_executable(bench_sph_throughput bench_sph_throughput.cpp)
target_compile_definitions(bench_sph_throughput PRIVATE MAGCHAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_sph_throughput PRIVATE magchain_engine fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11 magchain_warnings)

add_executable(bench_fp_bound bench_fp_bound.cpp)
# The engine's set of Highway targets (engine/CMakeLists.txt), so its dispatch table fits.
target_compile_definitions(bench_fp_bound PRIVATE HWY_COMPILE_ALL_ATTAINABLE
  HWY_DISABLED_TARGETS=HWY_SSSE3)
target_link_libraries(bench_fp_bound PRIVATE magchain_engine hwy::hwy fmt::fmt CLI11::CLI11
  magchain_warnings)

add_executable(sph_validation sph_validation.cpp)
target_link_libraries(sph_validation PRIVATE magchain_engine fmt::fmt CLI11::CLI11 magchain_warnings)

add_executable(bench_render bench_render.cpp)
target_compile_definitions(bench_render PRIVATE MAGCHAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_render PRIVATE magchain_app magchain_render fmt::fmt CLI11::CLI11 magchain_warnings)

add_executable(bench_sph_chain bench_sph_chain.cpp)
target_link_libraries(bench_sph_chain PRIVATE magchain_engine fmt::fmt CLI11::CLI11 magchain_warnings)

add_executable(bench_stream bench_stream.cpp)
target_link_libraries(bench_stream PRIVATE magchain_engine fmt::fmt CLI11::CLI11 magchain_warnings)

add_executable(bead_hydrodynamics bead_hydrodynamics.cpp)
target_link_libraries(bead_hydrodynamics PRIVATE magchain_engine magchain_reference fmt::fmt CLI11::CLI11 magchain_warnings)

add_executable(squeeze_force squeeze_force.cpp)
target_link_libraries(squeeze_force PRIVATE magchain_engine magchain_reference fmt::fmt CLI11::CLI11 magchain_warnings)

add_executable(chain_friction chain_friction.cpp)
target_link_libraries(chain_friction PRIVATE magchain_app magchain_reference fmt::fmt CLI11::CLI11 magchain_warnings)

# The benchmarks are one file each: one precompiled header (magchain_precompile, the
# top-level CMakeLists.txt) made for bench_sph_chain serves those that link fmt and CLI11
# (GCC takes a precompiled header compiled with fewer -D macros than the file's own, and
# ignores it, parsing the headers, when a macro it was made with is missing).
magchain_precompile(bench_sph_chain <fmt/core.h> <CLI/CLI.hpp>)
if(MAGCHAIN_PCH)
  foreach(b bench_sph_throughput sph_validation bench_render bench_stream bead_hydrodynamics
          squeeze_force chain_friction)
    target_precompile_headers(${b} REUSE_FROM bench_sph_chain)
  endforeach()
endif()
