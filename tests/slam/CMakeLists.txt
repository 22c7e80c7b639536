kazeslam_add_test_binary(slam_tests
  SOURCES
    test_camera.cpp
    test_jacobians.cpp
    test_state.cpp
    test_patches.cpp
    test_synthetic.cpp
    test_robustness.cpp
    test_map_management.cpp
    test_detector.cpp
    test_covariance_kernels.cpp
  LIBRARIES kazeslam::slam kazeslam::eval opencv_imgproc opencv_calib3d hwy::hwy)
