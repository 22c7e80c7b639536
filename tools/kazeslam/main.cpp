#include <exception>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"kazeslam: AKAZE nonlinear scale space and EKF MonoSLAM tools"};
  app.require_subcommand(1);
  kazeslam::cli::add_detect_command(app);
  kazeslam::cli::add_repeatability_command(app);
  kazeslam::cli::add_eval_command(app);
  kazeslam::cli::add_sequence_command(app);
  kazeslam::cli::add_render_command(app);
  kazeslam::cli::add_run_command(app);
  kazeslam::cli::add_demo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "kazeslam: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
