find_package(OpenCL REQUIRED)

# The OpenCL kernels are compiled into the library as string literals (kernels/embed_kernels.cmake),
# concatenated in this order: common.cl defines what the others use, band_scratch.h the band kernels'
# scratch layouts (which the host includes too), extrema.cl the candidate test that hessian.cl's band
# kernel runs.
set(kazeslam_kernel_names common.cl band_scratch.h filters.cl contrast.cl diffusion.cl extrema.cl hessian.cl)
list(TRANSFORM kazeslam_kernel_names PREPEND ${PROJECT_SOURCE_DIR}/kernels/ OUTPUT_VARIABLE kazeslam_kernel_files)
string(JOIN "," kazeslam_kernel_list ${kazeslam_kernel_files})
# In that order, for the test that compiles them with clang for GPU targets (tests/scalespace).
set_property(GLOBAL PROPERTY KAZESLAM_KERNEL_FILES ${kazeslam_kernel_files})
set(kazeslam_kernel_cpp ${CMAKE_CURRENT_BINARY_DIR}/opencl_kernel_sources.cpp)
add_custom_command(OUTPUT ${kazeslam_kernel_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${kazeslam_kernel_cpp} -DSOURCES=${kazeslam_kernel_list}
          -P ${PROJECT_SOURCE_DIR}/kernels/embed_kernels.cmake
  DEPENDS ${kazeslam_kernel_files} ${PROJECT_SOURCE_DIR}/kernels/embed_kernels.cmake
  COMMENT "Embedding the OpenCL kernels"
  VERBATIM)
# One literal per kernel file, longer than the 4095 characters ISO C++ promises to support.
set_source_files_properties(${kazeslam_kernel_cpp} PROPERTIES COMPILE_OPTIONS
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-overlength-strings>)

kazeslam_add_module(scalespace
  SOURCES
    options.cpp
    plan.cpp
    stages.cpp
    reference_backend.cpp
    cpu_kernels.cpp
    cpu_backend.cpp
    opencl_context.cpp
    opencl_backend.cpp
    ${kazeslam_kernel_cpp}
    extrema.cpp
    detector.cpp
    feature2d.cpp
  PUBLIC opencv_core opencv_features2d TBB::tbb
  PRIVATE opencv_imgproc hwy::hwy OpenCL::OpenCL)
# The host allocates the band kernels' scratch by the layouts the kernels use (kernels/band_scratch.h).
target_include_directories(kazeslam_scalespace PRIVATE ${PROJECT_SOURCE_DIR})
