# The kazeslam program end to end: output formats and error messages.
set(kazeslam_cli $<TARGET_FILE:kazeslam>)
set(graf1 ${KAZESLAM_OPENCV_SAMPLES_DIR}/graf1.png)

add_test(NAME cli.detect.json COMMAND ${kazeslam_cli} detect ${graf1} --width 320 --height 240 --repeat 2 --json)
set_tests_properties(cli.detect.json PROPERTIES
  PASS_REGULAR_EXPRESSION "\"keypoints\":[1-9][0-9]*,\"median_ms\":[0-9.e-]+.*\"backend\":\"cpu\",\"threads\":[0-9]+.*\"width\":320,\"height\":240")

add_test(NAME cli.detect.outputs COMMAND ${CMAKE_COMMAND}
  -DKAZESLAM=$<TARGET_FILE:kazeslam> -DIMAGE=${graf1} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/detect_outputs
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_detect_outputs.cmake)

add_test(NAME cli.detect.missing_image COMMAND ${kazeslam_cli} detect /nonexistent/image.png)
set_tests_properties(cli.detect.missing_image PROPERTIES
  PASS_REGULAR_EXPRESSION "kazeslam: error: image not found: /nonexistent/image.png")

add_test(NAME cli.detect.bad_threshold COMMAND ${kazeslam_cli} detect ${graf1} --threshold nan)
set_tests_properties(cli.detect.bad_threshold PROPERTIES
  PASS_REGULAR_EXPRESSION "invalid detector option threshold = nan")

# kazeslam run on the 37 real TUM frames, where the shared data is; FAST keeps it quick.
set(tum_first37 ${KAZESLAM_SHARED_DIR}/data/tum/rgbd_dataset_freiburg1_xyz_first37)
if(EXISTS ${tum_first37})
  add_test(NAME cli.run.tum_first37 COMMAND ${kazeslam_cli} run --sequence ${tum_first37} --detector fast --json)
  set_tests_properties(cli.run.tum_first37 PROPERTIES PASS_REGULAR_EXPRESSION
    "\"frames\":37,\"tracked_frames\":3[0-9],.*\"lost_frames\":0,.*\"ate_se3_rmse\":[0-9.e-]+,\"ate_sim3_rmse\":0\\.0[0-4]")
endif()

add_test(NAME cli.run.missing_sequence COMMAND ${kazeslam_cli} run --sequence /nonexistent/sequence)
set_tests_properties(cli.run.missing_sequence PROPERTIES
  PASS_REGULAR_EXPRESSION "kazeslam: error: sequence not found: /nonexistent/sequence")

add_test(NAME cli.run.unknown_detector COMMAND ${kazeslam_cli} run --sequence ${tum_first37} --detector sift)
set_tests_properties(cli.run.unknown_detector PROPERTIES
  PASS_REGULAR_EXPRESSION "unknown detector 'sift' \\(expected one of akaze, fast, orb, harris\\)")

# The README's main job, shortened: render, track, ATE and plot.
add_test(NAME cli.demo.short COMMAND ${kazeslam_cli} demo --out ${CMAKE_CURRENT_BINARY_DIR}/demo --duration 1)
set_tests_properties(cli.demo.short PROPERTIES
  PASS_REGULAR_EXPRESSION "rendered 31 frames.*frames: +[0-9]+ tracked.*ATE rmse: +[0-9.]+ m after SE\\(3\\) alignment, [0-9.]+ m after Sim\\(3\\).*trajectory plot written")

add_test(NAME cli.detect.opencl COMMAND ${kazeslam_cli} detect ${graf1} --backend opencl --width 320 --height 240 --repeat 1 --json)
set_tests_properties(cli.detect.opencl PROPERTIES
  PASS_REGULAR_EXPRESSION "\"keypoints\":[1-9][0-9]*.*\"backend\":\"opencl\"|no OpenCL platform")

add_test(NAME cli.detect.unknown_opencl_schedule COMMAND ${kazeslam_cli} detect ${graf1} --backend opencl --opencl-schedule tiles)
set_tests_properties(cli.detect.unknown_opencl_schedule PROPERTIES
  PASS_REGULAR_EXPRESSION "kazeslam: error: unknown OpenCL schedule 'tiles' \\(expected auto, bands or images\\)")

add_test(NAME cli.detect.draw_with_unknown_extension COMMAND ${kazeslam_cli} detect ${graf1} --repeat 1 --draw ${CMAKE_CURRENT_BINARY_DIR}/keypoints.xyz)
set_tests_properties(cli.detect.draw_with_unknown_extension PROPERTIES
  PASS_REGULAR_EXPRESSION "cannot write image [^ ]*keypoints.xyz: no image format for the extension '.xyz'")

add_test(NAME cli.detect.negative_width COMMAND ${kazeslam_cli} detect ${graf1} --width -5 --height 100)
set_tests_properties(cli.detect.negative_width PROPERTIES
  PASS_REGULAR_EXPRESSION "--width and --height go together and must be positive, got -5x100")

add_test(NAME cli.unknown_subcommand COMMAND ${kazeslam_cli} detekt ${graf1})
set_tests_properties(cli.unknown_subcommand PROPERTIES
  PASS_REGULAR_EXPRESSION "kazeslam: error: unknown subcommand 'detekt' \\(expected one of detect, repeatability, eval, sequence, render, run, demo\\)")

add_test(NAME cli.detect.too_many_threads COMMAND ${kazeslam_cli} detect ${graf1} --threads 2147483647)
set_tests_properties(cli.detect.too_many_threads PROPERTIES
  PASS_REGULAR_EXPRESSION "--threads: Value 2147483647 not in range 0 to 1024")

add_test(NAME cli.detect.opencl_band_count_does_not_matter COMMAND ${CMAKE_COMMAND}
  -DKAZESLAM=$<TARGET_FILE:kazeslam> -DIMAGE=${graf1} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/opencl_band_count
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_opencl_band_count.cmake)
set_tests_properties(cli.detect.opencl_band_count_does_not_matter PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: no OpenCL platform")

add_test(NAME cli.run.broken_sequences_are_refused_or_reported COMMAND ${CMAKE_COMMAND}
  -DKAZESLAM=$<TARGET_FILE:kazeslam> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/broken_sequences
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_sequences.cmake)

# Rendered motion blur along the real fr1_xyz trajectory, tracked to the end (issue: EKF MonoSLAM tests).
set(fr1_xyz ${KAZESLAM_SHARED_DIR}/data/tum/groundtruth/fr1_xyz.txt)
if(EXISTS ${fr1_xyz})
  add_test(NAME cli.run.rendered_fr1_xyz_blur COMMAND ${CMAKE_COMMAND}
    -DKAZESLAM=$<TARGET_FILE:kazeslam> -DTRAJECTORY=${fr1_xyz} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fr1_xyz_blur
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_render_and_track.cmake)
  set_tests_properties(cli.run.rendered_fr1_xyz_blur PROPERTIES TIMEOUT 600)
endif()
