# Runs every perf test with its candidate slowed by the fraction SLOWDOWN and passes only when each test
# that ran failed on its floor (the harnesses' "timing regression" or "work regression" message): a real
# regression of that size would be caught. A test failing for another reason, or passing, fails this
# check; the tests the harness skips (their floor here is committed to another slowdown) are left out.
# FILTER, a gtest filter, picks the tests (default: all). With VALGRIND and CALLGRIND_OUT the tests run
# under callgrind, as the work regression tests need (tests/perf/work_harness.hpp).
#   cmake -DPERF_TESTS=<perf_tests> -DSLOWDOWN=0.3 -DREPORT=<report.json> [-DFILTER=...]
#         [-DVALGRIND=<valgrind> -DCALLGRIND_OUT=<file>] -P check_injected_slowdown.cmake
if(NOT DEFINED FILTER)
  set(FILTER "*")
endif()
set(launcher)
if(DEFINED VALGRIND)
  set(launcher ${VALGRIND} -q --tool=callgrind --callgrind-out-file=${CALLGRIND_OUT})
  set(ENV{KAZESLAM_CALLGRIND_OUT} ${CALLGRIND_OUT})
endif()
set(ENV{KAZESLAM_PERF_INJECT_SLOWDOWN} ${SLOWDOWN})
file(REMOVE ${REPORT})  # so that a crash cannot leave the last run's report to be read
execute_process(COMMAND ${launcher} ${PERF_TESTS} --gtest_filter=${FILTER} --gtest_output=json:${REPORT}
  RESULT_VARIABLE exit_code)
if(NOT EXISTS ${REPORT})
  message(FATAL_ERROR "perf_tests wrote no report (exit code ${exit_code})")
endif()

file(READ ${REPORT} report)
set(caught 0)
set(skipped 0)
string(JSON suite_count LENGTH "${report}" testsuites)
math(EXPR last_suite "${suite_count} - 1")
foreach(s RANGE ${last_suite})
  string(JSON suite GET "${report}" testsuites ${s} name)
  string(JSON test_count LENGTH "${report}" testsuites ${s} testsuite)
  math(EXPR last_test "${test_count} - 1")
  foreach(t RANGE ${last_test})
    string(JSON test GET "${report}" testsuites ${s} testsuite ${t} name)
    string(JSON result GET "${report}" testsuites ${s} testsuite ${t} result)
    if(result STREQUAL "SKIPPED")
      math(EXPR skipped "${skipped} + 1")
      continue()
    endif()
    # Without failures the key is absent and the error variable holds the message (NOTFOUND otherwise).
    string(JSON failures ERROR_VARIABLE no_failures GET "${report}" testsuites ${s} testsuite ${t} failures)
    if(no_failures OR NOT failures MATCHES "(timing|work) regression")
      message(FATAL_ERROR "${suite}.${test} did not fail on its floor with a slowdown of ${SLOWDOWN}")
    endif()
    math(EXPR caught "${caught} + 1")
  endforeach()
endforeach()
if(caught EQUAL 0 AND skipped GREATER 0)
  # The harness skips the checks whose floor on this machine kind is not committed to catch this
  # slowdown; ctest reports this check as skipped through its SKIP_REGULAR_EXPRESSION.
  message(STATUS "skipped: no floor on this machine kind is committed to catch a slowdown of ${SLOWDOWN} (${skipped} tests)")
  return()
endif()
if(caught EQUAL 0)
  message(FATAL_ERROR "no perf test ran")
endif()
if(exit_code EQUAL 0)
  message(FATAL_ERROR "perf_tests passed with a slowdown of ${SLOWDOWN} injected")
endif()
message(STATUS "every floor caught the slowdown of ${SLOWDOWN} (${caught} tests)")
