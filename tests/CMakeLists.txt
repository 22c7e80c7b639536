include(GoogleTest)

# One test binary per module; data paths come from the CMake options so that tests skip cleanly.
function(kazeslam_test_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE
    KAZESLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    KAZESLAM_SHARED_DIR="${KAZESLAM_SHARED_DIR}"
    KAZESLAM_OPENCV_SAMPLES_DIR="${KAZESLAM_OPENCV_SAMPLES_DIR}")
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest_main kazeslam_test_warnings)
endfunction()

# A test executable whose tests ctest runs. TEST_PREFIX and PROPERTIES (LABELS, RUN_SERIAL...) apply to
# every test discovered in the binary.
function(kazeslam_add_test_binary name)
  cmake_parse_arguments(ARG "" "TEST_PREFIX" "SOURCES;LIBRARIES;PROPERTIES" ${ARGN})
  kazeslam_test_executable(${name} SOURCES ${ARG_SOURCES} LIBRARIES ${ARG_LIBRARIES})
  gtest_discover_tests(${name} TEST_PREFIX "${ARG_TEST_PREFIX}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${ARG_PROPERTIES})
endfunction()

add_subdirectory(scalespace)
add_subdirectory(eval)
add_subdirectory(render)
add_subdirectory(io)
add_subdirectory(slam)
add_subdirectory(pipeline)
add_subdirectory(viz)
add_subdirectory(install)
add_subdirectory(cli)
add_subdirectory(tools)
add_subdirectory(perf)
add_subdirectory(fuzz)
