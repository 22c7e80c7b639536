// Command-line options shared by the subcommands that run the detector.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "kazeslam/scalespace/options.hpp"

namespace kazeslam::cli {

// Adds one option per scale-space parameter (defaults: AKAZE's) writing into `options`;
// the diffusivity goes through `diffusivity_name` and is parsed by finish().
struct DetectorOptionsCli {
  scalespace::DetectorOptions options;
  std::string diffusivity_name = "g2";
  bool no_subpixel = false;

  void add_to(CLI::App& command);
  // Applies the parsed names and validates; throws std::invalid_argument naming a bad value.
  scalespace::DetectorOptions finish() const;
};

}  // namespace kazeslam::cli
