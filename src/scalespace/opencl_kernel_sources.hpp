// The OpenCL C source of the scale-space kernels (kernels/*.cl), embedded in the library at build time
// (kernels/embed_kernels.cmake), so that nothing is looked up on disk at run time.
#pragma once

#include <string_view>

namespace kazeslam::scalespace::opencl {

std::string_view kernel_source();

}  // namespace kazeslam::scalespace::opencl
