# The Python tools of tools/ on hand-written inputs (standard library only; skipped without python3).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tools tests not registered: no python3")
  return()
endif()
set(bench_report ${PROJECT_SOURCE_DIR}/tools/bench_report.py)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Each OpenCL schedule its own row (they once merged into one, showing the last one's time), times in
# any unit as ms, the median of repetitions, an errored run listed with its message, and OpenCV's
# OpenCL path left out of the CPU baseline (62 ms, the median of 58, 62 and 70).
add_test(NAME tools.bench_report.schedules_units_and_errors
  COMMAND ${Python3_EXECUTABLE} ${bench_report} ${data}/bench_schedules_and_errors.json)
set_tests_properties(tools.bench_report.schedules_units_and_errors PROPERTIES PASS_REGULAR_EXPRESSION
  "\\| cpu 2T \\| 4.25 \\| 1597 \\| 14.6x \\|.*\\| opencl \\| 6.18 \\| 1597 \\| 10.0x \\|.*\\| opencl schedule:images \\| 10.90 \\| 1597 \\| 5.7x \\|.*\\| opencv_akaze 1T \\| 62.00 \\|.*\\| opencl schedule:bands \\| error: no OpenCL platform \\|")

add_test(NAME tools.bench_report.refuses_a_nan_time
  COMMAND ${Python3_EXECUTABLE} ${bench_report} ${data}/bench_nan_time.json)
set_tests_properties(tools.bench_report.refuses_a_nan_time PROPERTIES PASS_REGULAR_EXPRESSION
  "bench_nan_time.json: benchmark 0 \\(cpu/threads:2/640/480/real_time\\): real_time is nan, not a positive number")

add_test(NAME tools.bench_report.refuses_a_missing_file COMMAND ${Python3_EXECUTABLE} ${bench_report} ${data}/absent.json)
set_tests_properties(tools.bench_report.refuses_a_missing_file PROPERTIES PASS_REGULAR_EXPRESSION
  "absent.json: cannot read: No such file or directory")
