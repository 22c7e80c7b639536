# Module render: motion-blurred image sequences of a textured room along camera trajectories, with exact
# ground truth, written as TUM RGB-D folders.
kazeslam_add_module(render
  SOURCES
    camera.cpp
    texture.cpp
    scene.cpp
    renderer.cpp
    sequence.cpp
    procedural_trajectory.cpp
  PUBLIC opencv_core Eigen3::Eigen kazeslam::eval kazeslam::io
  PRIVATE opencv_imgcodecs opencv_imgproc TBB::tbb)
# The default textures are the opencv-doc photographs; load_textures() names the directory when they are absent.
target_compile_definitions(kazeslam_render PRIVATE KAZESLAM_OPENCV_SAMPLES_DIR="${KAZESLAM_OPENCV_SAMPLES_DIR}")
