add_library(kazeslam_scalespace
  options.cpp
  plan.cpp
  stages.cpp
  reference_backend.cpp
  cpu_kernels.cpp
  cpu_backend.cpp
  extrema.cpp
  detector.cpp
  feature2d.cpp)
add_library(kazeslam::scalespace ALIAS kazeslam_scalespace)
set_target_properties(kazeslam_scalespace PROPERTIES EXPORT_NAME scalespace OUTPUT_NAME kazeslam_scalespace)
target_include_directories(kazeslam_scalespace
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kazeslam_scalespace
  PUBLIC opencv_core opencv_features2d TBB::tbb
  PRIVATE opencv_imgproc hwy::hwy $<BUILD_INTERFACE:kazeslam_warnings>)
install(TARGETS kazeslam_scalespace EXPORT kazeslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
