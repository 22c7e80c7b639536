add_executable(bench_detect bench_detect.cpp)
target_compile_definitions(bench_detect PRIVATE KAZESLAM_OPENCV_SAMPLES_DIR="${KAZESLAM_OPENCV_SAMPLES_DIR}")
target_link_libraries(bench_detect PRIVATE kazeslam::scalespace benchmark::benchmark opencv_features2d
                      opencv_imgcodecs opencv_imgproc kazeslam_test_warnings)

# The same benchmarks on the synthetic image only, without opencv_imgcodecs: its dependencies (24 MB of
# libraries against imgcodecs' 187 MB) fit the kit tools/device/make_kit.sh packs for a GPU machine.
add_executable(bench_detect_synthetic bench_detect.cpp)
target_compile_definitions(bench_detect_synthetic PRIVATE KAZESLAM_BENCH_SYNTHETIC_IMAGE)
target_link_libraries(bench_detect_synthetic PRIVATE kazeslam::scalespace benchmark::benchmark opencv_features2d
                      opencv_imgproc kazeslam_test_warnings)

add_executable(bench_filter bench_filter.cpp)
# The filter world is shared with the perf tests (tests/support/filter_world.hpp).
target_include_directories(bench_filter PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_filter PRIVATE kazeslam::slam benchmark::benchmark opencv_imgproc kazeslam_test_warnings)
