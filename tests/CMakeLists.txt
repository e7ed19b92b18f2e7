include(GoogleTest)
file(GLOB MAGCHAIN_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(magchain_unit_tests ${MAGCHAIN_UNIT_TESTS})
magchain_precompile(magchain_unit_tests <gtest/gtest.h>)
target_link_libraries(magchain_unit_tests PRIVATE magchain_app magchain_reference hwy::hwy GTest::gtest GTest::gtest_main magchain_warnings)
# The source tree: test_model_traits reads app/ and render/.
target_compile_definitions(magchain_unit_tests PRIVATE MAGCHAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# hwy: the tests of the SIMD targets mock the CPU's targets (hwy::SetSupportedTargetsForTest).
gtest_discover_tests(magchain_unit_tests DISCOVERY_TIMEOUT 60)

file(GLOB MAGCHAIN_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(magchain_cli_tests ${MAGCHAIN_CLI_TESTS})
target_compile_definitions(magchain_cli_tests PRIVATE
  MAGCHAIN_BIN="$<TARGET_FILE:magchain>" MAGCHAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# magchain_render: read_png, to look at the frames `magchain step` renders.
target_link_libraries(magchain_cli_tests PRIVATE magchain_render nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main magchain_warnings)
add_dependencies(magchain_cli_tests magchain)
# The distributed-sweep tests run mpirun when the program is built with MPI (app/CMakeLists.txt).
if(MAGCHAIN_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(magchain_cli_tests PRIVATE MAGCHAIN_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
gtest_discover_tests(magchain_cli_tests DISCOVERY_TIMEOUT 60)
add_subdirectory(render)
add_subdirectory(pipeline)

# The state stream (engine/io) and its commands (run writes it, play reads it).
file(GLOB MAGCHAIN_STREAM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stream/*.cpp)
add_executable(magchain_stream_tests ${MAGCHAIN_STREAM_TESTS})
magchain_precompile(magchain_stream_tests <gtest/gtest.h> <nlohmann/json.hpp>)
target_compile_definitions(magchain_stream_tests PRIVATE
  MAGCHAIN_BIN="$<TARGET_FILE:magchain>" MAGCHAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# cpp-httplib: the client of the `magchain serve` tests.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_TESTS REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(magchain_stream_tests PRIVATE magchain_app zstd::libzstd_shared GTest::gtest GTest::gtest_main
  PkgConfig::HTTPLIB_TESTS magchain_warnings)
add_dependencies(magchain_stream_tests magchain)
gtest_discover_tests(magchain_stream_tests DISCOVERY_TIMEOUT 60)

# `magchain live` in headless Chromium (chromium, chromium-driver, python3-selenium from
# scripts/setup.sh; Debian's /usr/bin/python3 has the selenium module). One browser at a time.
foreach(check_name
    "pause_step;PauseStopsTheStepCountStepSampleAdvancesOneSampleASecondPageViewsOnly"
    "slider_breaks;DraggingOmegaPastWcSetsTheSlidersValueAndTheChainBreaks"
    "view;ChoosingFig4InTheComboTurnsTheFrameToTheFig4Look"
    "save_resume;SaveCheckpointThenRunResumeContinuesTheSessionBitForBit"
    "playback;PlaybackPauseHoldsStepsMoveOneFrameTheSeekSliderShowsPlayOutsFramePlayAdvances"
    "lossless;TheLosslessFrameThePageShowsIsTheFramePlayOutRendersInBothViews")
  list(GET check_name 0 check)
  list(GET check_name 1 name)
  add_test(NAME LiveBrowser.${name}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_live_browser.py $<TARGET_FILE:magchain> ${check})
  set_tests_properties(LiveBrowser.${name} PROPERTIES TIMEOUT 120 RESOURCE_LOCK chromium)
endforeach()

# The fuzz harnesses' corpora replayed (tests/fuzz/CMakeLists.txt; scripts/fuzz.sh fuzzes).
if(NOT MAGCHAIN_FUZZ)
  add_subdirectory(fuzz)
endif()

# What `ctest` needs: the program and the test programs (scripts/test.sh builds only
# this target; the benchmarks are built by scripts/main.sh and `cmake --build build`).
add_custom_target(magchain_tests)
add_dependencies(magchain_tests magchain magchain_unit_tests magchain_cli_tests magchain_render_tests
  magchain_pipeline_tests magchain_stream_tests ${MAGCHAIN_FUZZ_REPLAYS})

# Install and relocate (docs/install.md): `cmake --install` into a temporary prefix, the
# prefix copied elsewhere, `magchain run quick --frames` from the copy against the build
# tree's program.
add_test(NAME Install.ARelocatedPrefixRunsQuickBitIdenticalToTheBuildTree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/relocated_prefix.sh ${PROJECT_BINARY_DIR}
    $<TARGET_FILE:magchain> ${PROJECT_SOURCE_DIR})

# The default build runs on any x86-64 machine (docs/simd.md): no instruction beyond
# SSE2 outside Highway's per-target functions. Only for the baseline build.
if(NOT MAGCHAIN_NATIVE AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME Install.TheDefaultBinaryNeedsOnlyTheX86_64BaselineOutsideTheSimdTargets
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/baseline_isa.sh $<TARGET_FILE:magchain>)
endif()
