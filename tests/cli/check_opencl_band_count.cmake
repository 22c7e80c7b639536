# On PoCL's CPU device every stage of each level runs in bands of rows, as many as the device's compute
# units ask for (those of the FED and the Hessian from the model of band_count.hpp); the keypoints must
# not depend on that. PoCL takes its compute units from the environment, read once per process
# (POCL_MAX_PTHREAD_COUNT in PoCL 3, POCL_CPU_MAX_CU_NUM since PoCL 4), hence one process per count: 1,
# 2 and 3. The device's description in the output says that the count took effect. Skips where no
# OpenCL platform exists.
#   cmake -DKAZESLAM=<kazeslam> -DIMAGE=<image> -DOUT=<dir> -P check_opencl_band_count.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
foreach(units 1 2 3)
  set(ENV{POCL_MAX_PTHREAD_COUNT} ${units})
  set(ENV{POCL_CPU_MAX_CU_NUM} ${units})
  execute_process(COMMAND ${KAZESLAM} detect ${IMAGE} --backend opencl --width 640 --height 480 --repeat 1
                          --keypoints ${OUT}/units${units}.csv
                  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(err MATCHES "no OpenCL platform")
    message(STATUS "skipped: no OpenCL platform")
    return()
  endif()
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "kazeslam detect --backend opencl with ${units} compute units failed: ${err}")
  endif()
  if(NOT out MATCHES "CPU, ${units} compute units")
    message(FATAL_ERROR "not a CPU device with ${units} compute units, as POCL_MAX_PTHREAD_COUNT and "
                        "POCL_CPU_MAX_CU_NUM asked: ${out}")
  endif()
endforeach()
file(STRINGS ${OUT}/units1.csv lines)
list(LENGTH lines line_count)
if(line_count LESS 100)
  message(FATAL_ERROR "only ${line_count} lines in ${OUT}/units1.csv: expected the keypoints of graf1")
endif()
foreach(units 2 3)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/units1.csv ${OUT}/units${units}.csv
                  RESULT_VARIABLE different)
  if(different)
    message(FATAL_ERROR "the keypoints with ${units} compute units (${OUT}/units${units}.csv) differ from those with 1")
  endif()
endforeach()
message(STATUS "identical keypoints with 1, 2 and 3 compute units (${line_count} lines)")
