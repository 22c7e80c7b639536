find_package(CLI11 REQUIRED)
add_executable(kazeslam
  main.cpp
  detect_command.cpp
  repeatability_command.cpp
  eval_command.cpp
  sequence_command.cpp
  render_command.cpp
  run_command.cpp
  progress_bar.cpp
  demo_command.cpp
  trajectory_plot.cpp
  options_cli.cpp
  timing.cpp)
target_link_libraries(kazeslam PRIVATE kazeslam::scalespace kazeslam::eval kazeslam::io kazeslam::render kazeslam::slam
                      kazeslam::pipeline kazeslam::viz CLI11::CLI11 opencv_imgcodecs opencv_imgproc kazeslam_warnings)
target_compile_definitions(kazeslam PRIVATE KAZESLAM_OPENCV_SAMPLES_DIR="${KAZESLAM_OPENCV_SAMPLES_DIR}")
install(TARGETS kazeslam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
