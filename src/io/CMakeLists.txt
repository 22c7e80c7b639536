# Module io: camera calibration (ORB-SLAM YAML, TUM presets) and image sequences (TUM RGB-D, EuRoC MAV,
# image folders, video files).
add_library(kazeslam_io
  text_lines.cpp
  calibration.cpp
  sequence.cpp
  image_list_sequence.cpp
  tum_sequence.cpp
  euroc_files.cpp
  euroc_sequence.cpp
  image_folder_sequence.cpp
  video_sequence.cpp
)
add_library(kazeslam::io ALIAS kazeslam_io)
set_target_properties(kazeslam_io PROPERTIES EXPORT_NAME io OUTPUT_NAME kazeslam_io)
target_include_directories(kazeslam_io
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kazeslam_io
  PUBLIC opencv_core kazeslam::eval
  PRIVATE opencv_imgcodecs opencv_imgproc opencv_videoio $<BUILD_INTERFACE:kazeslam_warnings>)
install(TARGETS kazeslam_io EXPORT kazeslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
