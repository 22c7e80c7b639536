// Command-line options shared by the subcommands: the detector's, and the range of a seed.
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

// The values a 64-bit seed takes: CLI11 wrapped -1 round to 2^64 - 1 and clamped larger numbers there.
inline CLI::Range seed_range() { return CLI::Range(0.0, 18446744073709551615.0); }

}  // namespace kazeslam::cli
