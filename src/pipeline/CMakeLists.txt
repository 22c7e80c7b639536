# Module pipeline: the tracker over a sequence with reading, detection and filtering overlapped.
find_package(Threads REQUIRED)
kazeslam_add_module(pipeline
  SOURCES
    pipeline.cpp
  PUBLIC opencv_core kazeslam::io kazeslam::slam
  PRIVATE Threads::Threads TBB::tbb)
