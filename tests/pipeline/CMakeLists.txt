kazeslam_add_test_binary(pipeline_tests
  SOURCES
    test_bounded_queue.cpp
    test_pipeline.cpp
  LIBRARIES kazeslam::pipeline kazeslam::render)
