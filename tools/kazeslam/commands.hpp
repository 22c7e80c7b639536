// The subcommands of the kazeslam program. Each registers itself on the CLI11 app and runs when chosen;
// errors reach main() as exceptions and become one line on stderr with exit code 1.
#pragma once

#include <CLI/CLI.hpp>

namespace kazeslam::cli {

void add_detect_command(CLI::App& app);
void add_repeatability_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_sequence_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_demo_command(CLI::App& app);

}  // namespace kazeslam::cli
