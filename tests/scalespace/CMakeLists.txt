find_package(OpenCL REQUIRED)

kazeslam_add_test_binary(scalespace_tests
  SOURCES
    test_plan.cpp
    test_stages.cpp
    test_cpu_backend.cpp
    test_opencl_backend.cpp
    test_backend_agreement.cpp
    test_bad_input.cpp
    test_opencv_parity.cpp
    test_selection.cpp
  LIBRARIES kazeslam::scalespace OpenCL::OpenCL opencv_imgcodecs opencv_imgproc hwy::hwy)
