# Timing regression tests: speed ratios measured within one process against committed floors
# (docs/performance.md, "Timing regression tests"). Label perf; RUN_SERIAL so that no other test runs
# beside them. The floors were measured in a Release build: other builds time other code.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(STATUS "perf tests not registered: their floors hold for a Release build, not ${CMAKE_BUILD_TYPE}")
  return()
endif()

kazeslam_add_test_binary(perf_tests
  SOURCES
    allocator_policy.cpp
    test_detect_ratios.cpp
    test_filter_ratio.cpp
    test_pipeline_ratio.cpp
    test_ratio_harness.cpp
  LIBRARIES kazeslam::scalespace kazeslam::slam kazeslam::pipeline kazeslam::render opencv_features2d opencv_imgcodecs opencv_imgproc
  TEST_PREFIX perf.
  PROPERTIES LABELS perf RUN_SERIAL TRUE)

# The same tests with every candidate slowed by 30%, 50% and 300%: each check whose floor on this machine
# kind is committed to catch that slowdown must fail on it (the others skip). Most floors catch 30%;
# those of ratios that drift by more than that on their own catch 50% or 300%
# (tests/perf/test_*_ratio*.cpp say which and why). The harness's own tests time nothing and are left out.
foreach(percent 30 50 300)
  math(EXPR whole "${percent} / 100")
  math(EXPR hundredths "${percent} % 100")
  add_test(NAME perf.injected_slowdown_${percent}_is_caught
    COMMAND ${CMAKE_COMMAND} -DPERF_TESTS=$<TARGET_FILE:perf_tests> -DSLOWDOWN=${whole}.${hundredths} -DFILTER=-RatioHarness.*
      -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/injected_slowdown_${percent}.json
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_injected_slowdown.cmake)
  set_tests_properties(perf.injected_slowdown_${percent}_is_caught
    PROPERTIES LABELS perf RUN_SERIAL TRUE TIMEOUT 600 SKIP_REGULAR_EXPRESSION "skipped: no floor")
endforeach()

# Work regression tests: the same pairs' instruction counts under callgrind (tests/perf/work_harness.hpp),
# which do not drift with the host's load, so that their floors catch 30% more work on any machine.
# Each test runs the binary under valgrind; run directly, the binary skips them.
find_program(KAZESLAM_VALGRIND valgrind)
if(NOT KAZESLAM_VALGRIND)
  message(STATUS "work regression tests not registered: no valgrind (tools/setup.sh installs it)")
  return()
endif()
kazeslam_test_executable(perf_work_tests
  SOURCES allocator_policy.cpp test_work_ratios.cpp
  LIBRARIES kazeslam::scalespace kazeslam::slam opencv_features2d opencv_imgcodecs opencv_imgproc)
set(callgrind_dir ${CMAKE_CURRENT_BINARY_DIR}/callgrind)
file(MAKE_DIRECTORY ${callgrind_dir})
foreach(check CpuDetectAgainstOpenCvAkaze CpuDetectAgainstReference FilterFrameAgainstFixedMatrixProduct)
  set(out ${callgrind_dir}/${check}.out)
  add_test(NAME perf.WorkRatio.${check}
    COMMAND ${KAZESLAM_VALGRIND} -q --tool=callgrind --callgrind-out-file=${out}
      $<TARGET_FILE:perf_work_tests> --gtest_filter=WorkRatio.${check})
  set_tests_properties(perf.WorkRatio.${check} PROPERTIES LABELS perf TIMEOUT 600
    ENVIRONMENT KAZESLAM_CALLGRIND_OUT=${out} SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
add_test(NAME perf.injected_work_30_is_caught
  COMMAND ${CMAKE_COMMAND} -DPERF_TESTS=$<TARGET_FILE:perf_work_tests> -DSLOWDOWN=0.30
    -DVALGRIND=${KAZESLAM_VALGRIND} -DCALLGRIND_OUT=${callgrind_dir}/injected.out
    -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/injected_work_30.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_injected_slowdown.cmake)
set_tests_properties(perf.injected_work_30_is_caught
  PROPERTIES LABELS perf TIMEOUT 900 SKIP_REGULAR_EXPRESSION "skipped: no floor")
