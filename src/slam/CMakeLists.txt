# Module slam: EKF MonoSLAM with inverse-depth features, active search by patches and 1-point RANSAC.
add_library(kazeslam_slam
  quaternion.cpp
  camera.cpp
  state.cpp
  propagation.cpp
  inverse_depth.cpp
  measurement.cpp
  feature_init.cpp
  ransac.cpp
  matcher.cpp
  patches.cpp
  map_management.cpp
  detector.cpp
  tracker.cpp
)
add_library(kazeslam::slam ALIAS kazeslam_slam)
set_target_properties(kazeslam_slam PROPERTIES EXPORT_NAME slam OUTPUT_NAME kazeslam_slam)
target_include_directories(kazeslam_slam
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kazeslam_slam
  PUBLIC opencv_core Eigen3::Eigen kazeslam::scalespace
  PRIVATE opencv_imgproc opencv_features2d $<BUILD_INTERFACE:kazeslam_warnings>)
install(TARGETS kazeslam_slam EXPORT kazeslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
