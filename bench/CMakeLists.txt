add_executable(bench_detect bench_detect.cpp)
target_compile_definitions(bench_detect PRIVATE KAZESLAM_OPENCV_SAMPLES_DIR="${KAZESLAM_OPENCV_SAMPLES_DIR}")
target_link_libraries(bench_detect PRIVATE kazeslam::scalespace benchmark::benchmark opencv_features2d
                      opencv_imgcodecs opencv_imgproc kazeslam_test_warnings)

add_executable(bench_filter bench_filter.cpp)
# The filter world is shared with the perf tests (tests/support/filter_world.hpp).
target_include_directories(bench_filter PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_filter PRIVATE kazeslam::slam benchmark::benchmark opencv_imgproc kazeslam_test_warnings)
