# Module slam: EKF MonoSLAM with inverse-depth features, active search by patches and 1-point RANSAC.
kazeslam_add_module(slam
  SOURCES
    allocator.cpp
    quaternion.cpp
    camera.cpp
    state.cpp
    propagation.cpp
    inverse_depth.cpp
    covariance_kernels.cpp
    correlation_kernels.cpp
    measurement.cpp
    feature_init.cpp
    ransac.cpp
    matcher.cpp
    patches.cpp
    map_management.cpp
    detector.cpp
    tracker.cpp
  PUBLIC opencv_core Eigen3::Eigen kazeslam::scalespace kazeslam::io
  PRIVATE opencv_imgproc opencv_features2d hwy::hwy TBB::tbb)
