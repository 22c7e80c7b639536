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

# The kernels as the library embeds them, compiled by clang (which PoCL depends on) for NVIDIA's OpenCL
# target and for SPIR at a GPU's vector width, warnings as errors: what a GPU driver's compiler sees,
# checked where no GPU is. PoCL's own build of them covers the CPU widths.
find_program(KAZESLAM_CLANG NAMES clang-15 clang)
if(KAZESLAM_CLANG)
  get_property(kernel_files GLOBAL PROPERTY KAZESLAM_KERNEL_FILES)
  string(JOIN "," kernel_list ${kernel_files})
  add_test(NAME scalespace.kernels_compile_for_gpu_targets
    COMMAND ${CMAKE_COMMAND} -DCLANG=${KAZESLAM_CLANG} -DSOURCES=${kernel_list}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/gpu_kernels -P ${CMAKE_CURRENT_SOURCE_DIR}/check_kernels_compile.cmake)
  set_tests_properties(scalespace.kernels_compile_for_gpu_targets PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
else()
  message(STATUS "scalespace.kernels_compile_for_gpu_targets not registered: no clang")
endif()

# The OpenCL tests and the backends' agreement with the reference, without opencv_imgcodecs (their cases
# on image files skip), for the GPU kit of tools/device/ to run on a GPU. Not registered with ctest: the
# same tests run in scalespace_tests; tools.device_kit_runs_here runs this binary through the kit.
kazeslam_test_executable(opencl_device_tests
  SOURCES test_opencl_backend.cpp test_backend_agreement.cpp
  LIBRARIES kazeslam::scalespace OpenCL::OpenCL opencv_imgproc hwy::hwy)
target_compile_definitions(opencl_device_tests PRIVATE KAZESLAM_TESTS_WITHOUT_IMAGE_FILES)
