#include <exception>
#include <iostream>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "commands.hpp"

namespace {

// The filter builds a new covariance (about 1 MB with 60 features) whenever the map changes, several
// times a frame. glibc serves blocks that large from fresh mappings or trims them off the heap once
// freed, so each new one faults its pages in again: 0.9 ms to delete two of 60 features, 0.07 ms with
// the memory kept in the process, and map management 1.17 -> 0.78 ms a frame on the fr1_room render
// (docs/performance.md). The CLI keeps freed memory instead (a fixed mapping threshold also stops glibc
// from moving it). A failed mallopt only leaves the default behaviour.
void keep_freed_memory_in_process() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory_in_process();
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
  }
  return 0;
}
