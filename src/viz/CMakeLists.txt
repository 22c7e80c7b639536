# Module viz: the per-frame tracking overlay (the paper's Fig. 3) and its outputs: PNG files, a video, a window.
kazeslam_add_module(viz
  SOURCES
    overlay.cpp
    frame_selection.cpp
  PUBLIC opencv_core opencv_videoio kazeslam::slam
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_highgui)
