find_package(CLI11 REQUIRED)
add_executable(kazeslam
  main.cpp
  detect_command.cpp
  repeatability_command.cpp
  eval_command.cpp
  sequence_command.cpp
  render_command.cpp
  run_command.cpp
  demo_command.cpp
  trajectory_plot.cpp
  options_cli.cpp
  timing.cpp)
target_link_libraries(kazeslam PRIVATE kazeslam::scalespace kazeslam::eval CLI11::CLI11 opencv_imgcodecs
                      opencv_imgproc kazeslam_warnings)
install(TARGETS kazeslam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(kazeslam PRIVATE KAZESLAM_OPENCV_SAMPLES_DIR="${KAZESLAM_OPENCV_SAMPLES_DIR}")
target_link_libraries(kazeslam PRIVATE kazeslam::render)
target_link_libraries(kazeslam PRIVATE kazeslam::io)
target_link_libraries(kazeslam PRIVATE kazeslam::slam)
