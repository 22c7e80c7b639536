#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "kazeslam/slam/allocator.hpp"

int main(int argc, char** argv) {
  kazeslam::slam::keep_freed_memory_in_process();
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
    // CLI11 answers an unknown first word with "A subcommand is required", which does not say which.
    if (argc > 1 && argv[1][0] != '-') app.get_subcommand(argv[1]);
  } catch (const CLI::OptionNotFound&) {
    std::string known;
    for (const CLI::App* command : app.get_subcommands({})) known += (known.empty() ? "" : ", ") + command->get_name();
    std::cerr << "kazeslam: error: unknown subcommand '" << argv[1] << "' (expected one of " << known << ")\n";
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "kazeslam: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "kazeslam: error: an exception of unknown type\n";
    return 1;
  }
  return 0;
}
