# Module eval: detector repeatability (Oxford protocol) and trajectory evaluation (ATE/RPE).
kazeslam_add_module(eval
  SOURCES repeatability.cpp trajectory.cpp association.cpp alignment.cpp ate.cpp
  PUBLIC opencv_core Eigen3::Eigen
  PRIVATE opencv_imgproc)
