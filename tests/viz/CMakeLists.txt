kazeslam_add_test_binary(viz_tests
  SOURCES
    test_overlay.cpp
    test_frame_selection.cpp
  LIBRARIES kazeslam::viz opencv_imgcodecs opencv_videoio
  TEST_PREFIX viz.)
# The sink's tests write here, inside the build tree, and leave the files for a look at the overlay.
target_compile_definitions(viz_tests PRIVATE KAZESLAM_VIZ_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
