# Fuzz targets: every reader of the files users hand kazeslam, and the detector, held to the rules of
# fuzz_support.hpp. With KAZESLAM_FUZZ (Clang) they are libFuzzer binaries over a tree built with
# AddressSanitizer and UndefinedBehaviorSanitizer, which tools/fuzz.sh builds and runs; otherwise each
# replays its committed corpus (corpus/TARGET/: seeds and the inputs that once broke a rule), a test in
# every build.
set(fuzz_targets
  tum_trajectory=kazeslam::eval
  calibration_yaml=kazeslam::io
  euroc_ground_truth=kazeslam::io
  euroc_sensor_yaml=kazeslam::io
  image_lists=kazeslam::io
  homography=kazeslam::eval
  detector=kazeslam::scalespace)

foreach(entry ${fuzz_targets})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 library)
  set(target fuzz_${name})
  add_executable(${target} fuzz_${name}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE ${library} kazeslam_test_warnings)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(KAZESLAM_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.${name}.corpus COMMAND ${target} -runs=0 ${corpus})
  else()
    target_sources(${target} PRIVATE replay_main.cpp)
    add_test(NAME fuzz.${name}.corpus COMMAND ${target} ${corpus})
  endif()
  set_tests_properties(fuzz.${name}.corpus PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
