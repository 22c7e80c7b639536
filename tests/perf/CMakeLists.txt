# Timing regression tests: speed ratios measured within one process against committed floors
# (docs/performance.md, "Timing regression tests"). Label perf; RUN_SERIAL so that no other test runs
# beside them. The floors were measured in a Release build: other builds time other code.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(STATUS "perf tests not registered: their floors hold for a Release build, not ${CMAKE_BUILD_TYPE}")
  return()
endif()

kazeslam_add_test_binary(perf_tests
  SOURCES
    test_detect_ratios.cpp
    test_filter_ratio.cpp
    test_pipeline_ratio.cpp
  LIBRARIES kazeslam::scalespace kazeslam::slam kazeslam::pipeline kazeslam::render opencv_features2d opencv_imgcodecs opencv_imgproc
  TEST_PREFIX perf.
  PROPERTIES LABELS perf RUN_SERIAL TRUE)

# The same tests with every candidate slowed by 30% must all fail on their floors. The pipeline's ratio
# moves by more than that with where the host places the two vCPUs (2.08-2.61x measured), so its floor
# sits lower and is shown to catch a 50% slowdown instead (tests/perf/test_pipeline_ratio.cpp).
add_test(NAME perf.injected_slowdown_is_caught
  COMMAND ${CMAKE_COMMAND} -DPERF_TESTS=$<TARGET_FILE:perf_tests> -DSLOWDOWN=0.3 -DFILTER=-PipelineRatio.*
    -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/injected_slowdown.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_injected_slowdown.cmake)
add_test(NAME perf.injected_pipeline_slowdown_is_caught
  COMMAND ${CMAKE_COMMAND} -DPERF_TESTS=$<TARGET_FILE:perf_tests> -DSLOWDOWN=0.5 -DFILTER=PipelineRatio.*
    -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/injected_pipeline_slowdown.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_injected_slowdown.cmake)
set_tests_properties(perf.injected_slowdown_is_caught perf.injected_pipeline_slowdown_is_caught
  PROPERTIES LABELS perf RUN_SERIAL TRUE TIMEOUT 600)
