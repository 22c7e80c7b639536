# Module io: camera calibration (ORB-SLAM YAML, TUM presets) and image sequences (TUM RGB-D, EuRoC MAV,
# image folders, video files).
kazeslam_add_module(io
  SOURCES
    text_lines.cpp
    yaml_entries.cpp
    calibration.cpp
    sequence.cpp
    image_list_sequence.cpp
    tum_sequence.cpp
    euroc_files.cpp
    euroc_sequence.cpp
    image_folder_sequence.cpp
    video_sequence.cpp
    image_file.cpp
  PUBLIC opencv_core kazeslam::eval
  PRIVATE opencv_imgcodecs opencv_imgproc opencv_videoio)
