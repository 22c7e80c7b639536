kazeslam_add_test_binary(eval_tests
  SOURCES
    test_repeatability.cpp
    test_trajectory_io.cpp
    test_association.cpp
    test_trajectory_eval.cpp
  LIBRARIES kazeslam::eval opencv_imgcodecs opencv_imgproc opencv_features2d)
