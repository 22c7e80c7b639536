kazeslam_add_test_binary(scalespace_tests
  SOURCES
    test_opencv_parity.cpp
  LIBRARIES kazeslam::scalespace opencv_imgcodecs opencv_imgproc)
