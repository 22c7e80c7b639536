kazeslam_add_test_binary(io_tests
  SOURCES
    test_calibration.cpp
    test_tum_sequence.cpp
    test_euroc_sequence.cpp
    test_folder_and_video.cpp
    test_open_sequence.cpp
    test_tum_shared_data.cpp
  LIBRARIES kazeslam::io opencv_imgcodecs opencv_videoio)

# kazeslam sequence end to end: the shared TUM frames when present, and a folder that is no sequence.
set(tum_first37 ${KAZESLAM_SHARED_DIR}/data/tum/rgbd_dataset_freiburg1_xyz_first37)
if(EXISTS ${tum_first37}/rgb.txt)
  add_test(NAME cli.sequence.tum_json COMMAND $<TARGET_FILE:kazeslam> sequence ${tum_first37} --json)
  set_tests_properties(cli.sequence.tum_json PROPERTIES PASS_REGULAR_EXPRESSION
    "\"layout\":\"tum-rgb\",\"frames\":37,.*\"source\":\"preset fr1 \\(from the folder name\\)\"},\"missing_frames\":\\[\\],\"ground_truth\":{\"poses\":")
endif()
add_test(NAME cli.sequence.unknown_layout
  COMMAND $<TARGET_FILE:kazeslam> sequence ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli.sequence.unknown_layout PROPERTIES PASS_REGULAR_EXPRESSION
  "kazeslam: error: unknown sequence layout: [^\n]*tests/io \\(expected")
