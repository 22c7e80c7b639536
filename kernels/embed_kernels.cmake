# Writes OUTPUT, a C++ file defining kazeslam::scalespace::opencl::kernel_source() as the OpenCL C
# files of SOURCES (a comma-separated list, concatenated in that order), so that the library needs
# no kernel files at run time. Each file starts with a #line directive naming it, so that build logs
# point into kernels/*.cl.
#   cmake -DOUTPUT=out.cpp -DSOURCES=a.cl,b.cl -P embed_kernels.cmake
set(delimiter "kazeslam_cl")
string(REPLACE "," ";" sources "${SOURCES}")
set(body "")
foreach(source IN LISTS sources)
  file(READ "${source}" text)
  if(text MATCHES "\\)${delimiter}\"")
    message(FATAL_ERROR "${source} contains the raw-string delimiter )${delimiter}\"")
  endif()
  get_filename_component(name "${source}" NAME)
  string(APPEND body "R\"${delimiter}(#line 1 \"${name}\"\n${text})${delimiter}\"\n")
endforeach()
file(WRITE "${OUTPUT}"
"// Generated from kernels/*.cl by kernels/embed_kernels.cmake; edit those files instead.
#include \"scalespace/opencl_kernel_sources.hpp\"

namespace kazeslam::scalespace::opencl {

std::string_view kernel_source() {
  static constexpr char source[] =
${body};
  return {source, sizeof(source) - 1};
}

}  // namespace kazeslam::scalespace::opencl
")
