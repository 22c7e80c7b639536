kazeslam_add_test_binary(render_tests
  SOURCES
    test_camera_texture.cpp
    test_sharp_frame.cpp
    test_motion_blur.cpp
    test_sequence.cpp
  LIBRARIES kazeslam::render kazeslam::io opencv_imgcodecs opencv_imgproc TBB::tbb)

# The kazeslam render command end to end: a tiny render, and one clear message per kind of bad input.
set(kazeslam_cli $<TARGET_FILE:kazeslam>)
set(render_out ${CMAKE_CURRENT_BINARY_DIR}/cli_render)

add_test(NAME cli.render.builtin_path COMMAND ${kazeslam_cli} render --out ${render_out}/builtin --duration 1
         --width 64 --height 48 --max-frames 3)
set_tests_properties(cli.render.builtin_path PROPERTIES
  PASS_REGULAR_EXPRESSION "rendered 3 frames of 64x48 along the built-in hand-held path")

add_test(NAME cli.render.missing_trajectory COMMAND ${kazeslam_cli} render --trajectory /nonexistent/gt.txt
         --out ${render_out}/missing)
set_tests_properties(cli.render.missing_trajectory PROPERTIES
  PASS_REGULAR_EXPRESSION "kazeslam: error: trajectory file not found: /nonexistent/gt.txt")

# A regular file where the output folder should be created.
add_test(NAME cli.render.unwritable_out COMMAND ${kazeslam_cli} render --duration 1 --max-frames 1
         --out ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/out)
set_tests_properties(cli.render.unwritable_out PROPERTIES PASS_REGULAR_EXPRESSION
  "kazeslam: error: cannot create output directory ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/out")

set(fr1_xyz ${KAZESLAM_SHARED_DIR}/data/tum/groundtruth/fr1_xyz.txt)
if(EXISTS ${fr1_xyz})
  add_test(NAME cli.render.missing_timestamps COMMAND ${kazeslam_cli} render --trajectory ${fr1_xyz}
           --timestamps /nonexistent/rgb.txt --out ${render_out}/missing)
  set_tests_properties(cli.render.missing_timestamps PROPERTIES
    PASS_REGULAR_EXPRESSION "kazeslam: error: timestamps file not found: /nonexistent/rgb.txt")
  # fr1_room's frames were recorded on another day than fr1_xyz's poses.
  set(fr1_room_rgb ${KAZESLAM_SHARED_DIR}/data/tum/rgb_timestamps/fr1_room.txt)
  add_test(NAME cli.render.stamps_outside COMMAND ${kazeslam_cli} render --trajectory ${fr1_xyz}
           --timestamps ${fr1_room_rgb} --out ${render_out}/outside)
  set_tests_properties(cli.render.stamps_outside PROPERTIES PASS_REGULAR_EXPRESSION
    "timestamps file ${fr1_room_rgb}: no frame stamp lies within the trajectory's time range")
endif()
