# The threads of the pipeline: the engine session and the session render thread. Built
# alone for the ThreadSanitizer pass of scripts/test.sh (-DMAGCHAIN_TSAN=ON).
file(GLOB MAGCHAIN_PIPELINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(magchain_pipeline_tests ${MAGCHAIN_PIPELINE_TESTS})
target_link_libraries(magchain_pipeline_tests PRIVATE magchain_app magchain_render GTest::gtest GTest::gtest_main
  magchain_warnings)
gtest_discover_tests(magchain_pipeline_tests DISCOVERY_TIMEOUT 60)
