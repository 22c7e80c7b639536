# Module eval: detector repeatability (Oxford protocol) and trajectory evaluation (ATE/RPE).
add_library(kazeslam_eval
  repeatability.cpp
  trajectory.cpp
  association.cpp
  alignment.cpp
  ate.cpp
)
add_library(kazeslam::eval ALIAS kazeslam_eval)
set_target_properties(kazeslam_eval PROPERTIES EXPORT_NAME eval OUTPUT_NAME kazeslam_eval)
target_include_directories(kazeslam_eval
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kazeslam_eval
  PUBLIC opencv_core Eigen3::Eigen
  PRIVATE opencv_imgproc $<BUILD_INTERFACE:kazeslam_warnings>)
install(TARGETS kazeslam_eval EXPORT kazeslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
