# The Python tools of tools/ on hand-written inputs (standard library only; skipped without python3).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tools tests not registered: no python3")
  return()
endif()
set(bench_report ${PROJECT_SOURCE_DIR}/tools/bench_report.py)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Each OpenCL schedule its own row (they once merged into one, showing the last one's time), times in
# any unit as ms, the median of repetitions, an errored run listed with its message, OpenCV's OpenCL
# path left out of the CPU baseline (62 ms, the median of 58, 62 and 70), and the kazeslam backends'
# keypoint counts compared (OpenCV's AKAZE, another implementation, is not).
add_test(NAME tools.bench_report.schedules_units_and_errors
  COMMAND ${Python3_EXECUTABLE} ${bench_report} ${data}/bench_schedules_and_errors.json)
set_tests_properties(tools.bench_report.schedules_units_and_errors PROPERTIES PASS_REGULAR_EXPRESSION
  "\\| cpu 2T \\| 4.25 \\| 1597 \\| 14.6x \\|.*\\| opencl \\| 6.18 \\| 1597 \\| 10.0x \\|.*\\| opencl schedule:images \\| 10.90 \\| 1597 \\| 5.7x \\|.*\\| opencv_akaze 1T \\| 62.00 \\|.*\\| opencl schedule:bands \\| error: no OpenCL platform \\|.*Keypoints: the same 1597 from every kazeslam backend")
# The same run with one backend's count 1% off.
add_test(NAME tools.bench_report.keypoints_that_differ
  COMMAND ${Python3_EXECUTABLE} ${bench_report} ${data}/bench_keypoints_differ.json)
set_tests_properties(tools.bench_report.keypoints_that_differ PROPERTIES PASS_REGULAR_EXPRESSION
  "Keypoints differ between kazeslam backends: cpu 2T 1597, opencl 1597, opencl schedule:images 1581 \\(largest difference 1.0%\\)")

add_test(NAME tools.bench_report.refuses_a_nan_time
  COMMAND ${Python3_EXECUTABLE} ${bench_report} ${data}/bench_nan_time.json)
set_tests_properties(tools.bench_report.refuses_a_nan_time PROPERTIES PASS_REGULAR_EXPRESSION
  "bench_nan_time.json: benchmark 0 \\(cpu/threads:2/640/480/real_time\\): real_time is nan, not a positive number")

add_test(NAME tools.bench_report.refuses_a_missing_file COMMAND ${Python3_EXECUTABLE} ${bench_report} ${data}/absent.json)
set_tests_properties(tools.bench_report.refuses_a_missing_file PROPERTIES PASS_REGULAR_EXPRESSION
  "absent.json: cannot read: No such file or directory")

if(KAZESLAM_BUILD_BENCH)  # the kit packs a benchmark binary
  # The GPU kit of tools/device/ on this machine's OpenCL device: packed from this build tree, every
  # library but glibc's and GCC's from the kit (make_kit.sh checks it), the kit's OpenCL and agreement
  # tests passed, and the check's report with the same keypoints from the opencl and cpu backends at
  # 640x480 (1138 on the synthetic image).
  add_test(NAME tools.device_kit_runs_here
    COMMAND bash -c "'${PROJECT_SOURCE_DIR}/tools/device/make_kit.sh' --build '${PROJECT_BINARY_DIR}' && '${PROJECT_SOURCE_DIR}/tools/device/opencl_gpu_check.sh' --kit '${PROJECT_BINARY_DIR}/device_kit' --out '${CMAKE_CURRENT_BINARY_DIR}/device_check' --min-time 0.01")
  set_tests_properties(tools.device_kit_runs_here PROPERTIES
    PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] [0-9]+ tests.*### 640x480[^#]*Keypoints: the same 1138 from every kazeslam backend"
    FAIL_REGULAR_EXPRESSION "\\[  FAILED  \\]"
    SKIP_REGULAR_EXPRESSION "no OpenCL platform")
endif()
