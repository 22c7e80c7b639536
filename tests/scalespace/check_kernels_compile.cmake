# Concatenates the kernel files as kernels/embed_kernels.cmake embeds them and compiles the result with
# clang for the OpenCL targets of NVIDIA's driver (nvptx64-nvidia-nvcl) and SPIR (spir64), OpenCL C 1.2,
# VECTOR_WIDTH 4 (what the backend builds for GPUs), -Wall -Wextra -Werror. A clang without such a target
# skips the check.
#   cmake -DCLANG=clang -DSOURCES=a.cl,b.cl -DOUT=<folder> -P check_kernels_compile.cmake
string(REPLACE "," ";" sources "${SOURCES}")
file(MAKE_DIRECTORY "${OUT}")
set(all "${OUT}/all_kernels.cl")
file(WRITE "${all}" "")
foreach(source IN LISTS sources)
  file(READ "${source}" text)
  file(APPEND "${all}" "#line 1 \"${source}\"\n${text}")  # messages name the kernel file and line
endforeach()
foreach(target nvptx64-nvidia-nvcl spir64)
  execute_process(
    COMMAND "${CLANG}" -x cl -cl-std=CL1.2 -target ${target} -Xclang -finclude-default-header -DVECTOR_WIDTH=4
            -cl-fp32-correctly-rounded-divide-sqrt -fsyntax-only -Wall -Wextra -Werror "${all}"
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(output MATCHES "unknown target triple|unable to create target")
    message("skipped: ${CLANG} has no ${target} target")
    return()
  endif()
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "the kernels do not compile for ${target}:\n${output}")
  endif()
  message(STATUS "${target}: the kernels compile")
endforeach()
