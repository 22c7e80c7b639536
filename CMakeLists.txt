cmake_minimum_required(VERSION 3.25)
project(kazeslam VERSION 0.1.0 DESCRIPTION "Fast visual localisation: AKAZE scale space and EKF MonoSLAM" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(KAZESLAM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(KAZESLAM_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(KAZESLAM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# The fuzz targets of tests/fuzz as libFuzzer binaries, over a tree built with AddressSanitizer,
# UndefinedBehaviorSanitizer and libFuzzer's coverage (Clang; tools/fuzz.sh).
option(KAZESLAM_FUZZ "Build the fuzz targets with libFuzzer and the tree with sanitizers (Clang)" OFF)
set(KAZESLAM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Read-only shared data (paper, Oxford and TUM data); tests that need it skip when it is absent")
set(KAZESLAM_OPENCV_SAMPLES_DIR "/usr/share/doc/opencv-doc/examples/data" CACHE PATH
    "Sample images installed by Debian's opencv-doc package (graf1.png, graf3.png, ...)")

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d videoio highgui)
find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

include(cmake/Warnings.cmake)
if(KAZESLAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR
      "KAZESLAM_FUZZ needs Clang's libFuzzer, not ${CMAKE_CXX_COMPILER_ID} (tools/fuzz.sh sets CXX=clang++-15)")
  endif()
  # Every library the targets call is instrumented, so that the fuzzer sees their branches and the
  # sanitizers their memory and arithmetic; the first undefined behaviour aborts like a crash.
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
include(GNUInstallDirs)
include(cmake/Modules.cmake)

add_subdirectory(src)
add_subdirectory(tools)

if(KAZESLAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(KAZESLAM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

include(cmake/Install.cmake)
