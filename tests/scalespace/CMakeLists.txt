kazeslam_add_test_binary(scalespace_tests
  SOURCES
    test_plan.cpp
    test_stages.cpp
    test_cpu_backend.cpp
    test_bad_input.cpp
    test_opencv_parity.cpp
  LIBRARIES kazeslam::scalespace opencv_imgcodecs opencv_imgproc)
