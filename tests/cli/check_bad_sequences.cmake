# `kazeslam run` on a small rendered sequence broken in three ways, each of which once tracked nothing and
# exited 0: a calibration for another image size (and a preset for one), a distortion that cannot be
# inverted inside the image, and a frame that cannot be decoded, which must be named on stderr while
# the others are tracked.
#   cmake -DKAZESLAM=<kazeslam> -DOUT=<folder> -P check_bad_sequences.cmake
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${KAZESLAM} render --out ${OUT}/sequence --width 160 --height 120 --max-frames 6
                RESULT_VARIABLE result ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "kazeslam render failed: ${err}")
endif()

# Copies the rendered sequence to ${OUT}/NAME and replaces FIELD's line in its calibration by VALUE.
function(copy_with_calibration name field value)
  file(COPY ${OUT}/sequence/ DESTINATION ${OUT}/${name})
  file(READ ${OUT}/${name}/calibration.yaml yaml)
  string(REGEX REPLACE "${field}: [^\n]*" "${field}: ${value}" yaml "${yaml}")
  file(WRITE ${OUT}/${name}/calibration.yaml "${yaml}")
endfunction()

# Runs kazeslam with ARGN and fails unless it exits non-zero with stderr matching PATTERN.
function(expect_error pattern)
  execute_process(COMMAND ${KAZESLAM} ${ARGN} RESULT_VARIABLE result OUTPUT_QUIET ERROR_VARIABLE err)
  if(result EQUAL 0 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "kazeslam ${ARGN}: exit ${result}, stderr '${err}', expected an error matching '${pattern}'")
  endif()
endfunction()

copy_with_calibration(wide_calibration Camera.width 640)
expect_error("frame 0 \\([^)]*0.000000.png\\) is 160x120 but the calibration \\([^)]*wide_calibration/calibration.yaml\\) is for 640x120 images"
             run --sequence ${OUT}/wide_calibration --no-progress)
expect_error("is 160x120 but the calibration \\(--preset fr2\\) is for 640x480 images"
             run --sequence ${OUT}/sequence --preset fr2 --no-progress)
copy_with_calibration(folded_lens Camera.k1 1e30)
expect_error("calibration \\([^)]*folded_lens/calibration.yaml\\): camera intrinsics: the lens distortion cannot be inverted at pixel \\(0, 0\\)"
             run --sequence ${OUT}/folded_lens --no-progress)

file(COPY ${OUT}/sequence/ DESTINATION ${OUT}/corrupt_frame)
file(GLOB frames ${OUT}/corrupt_frame/rgb/*.png)
list(SORT frames)
list(GET frames 2 third)
file(WRITE ${third} "not a PNG")
execute_process(COMMAND ${KAZESLAM} run --sequence ${OUT}/corrupt_frame --no-progress --json
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
get_filename_component(third_name ${third} NAME)
if(NOT result EQUAL 0 OR NOT err MATCHES "frame 2 not tracked: cannot decode image [^\n]*${third_name}")
  message(FATAL_ERROR "corrupt frame: exit ${result}, stderr '${err}'")
endif()
string(JSON frames GET "${out}" frames)
if(NOT frames EQUAL 6)
  message(FATAL_ERROR "corrupt frame: ${frames} frames reported, expected all 6: ${out}")
endif()
message(STATUS "every broken sequence was refused or reported")
