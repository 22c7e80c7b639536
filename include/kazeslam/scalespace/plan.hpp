// The plan of one scale-space computation: everything that depends only on the options and the image
// size (level geometry, sigmas, evolution times, FED step sizes, derivative radii). Computed once per
// (options, size) and executed by every backend, so that the backends differ only in how they compute.
#pragma once

#include <cstddef>
#include <vector>

#include "kazeslam/scalespace/options.hpp"

namespace kazeslam::scalespace {

struct LevelGeometry {
  int octave = 0;
  int sublevel = 0;
  int width = 0;   // int(W / 2^octave)
  int height = 0;  // int(H / 2^octave)
  float sigma = 0.0f;           // sigma0 * 2^(sublevel/S + octave), full-resolution pixels
  float evolution_time = 0.0f;  // sigma^2 / 2
  int derivative_radius = 0;    // s = round(sigma * derivative_factor / 2^octave), level pixels
  int border = 0;               // keypoints need at least this many level pixels to the border
  float octave_scale = 1.0f;    // 2^octave
};

struct ScaleSpacePlan {
  DetectorOptions options;
  int width = 0;
  int height = 0;
  std::vector<LevelGeometry> levels;
  // fed_steps[i] are the FED step sizes tau_j taking level i to level i+1, in execution order.
  std::vector<std::vector<float>> fed_steps;
  // Size of the Gaussian kernel for sigma0 at level 0 (odd).
  int base_kernel_size = 0;

  std::size_t level_count() const { return levels.size(); }
  bool starts_octave(std::size_t level) const {
    return level > 0 && levels[level].octave != levels[level - 1].octave;
  }
};

// Throws std::invalid_argument for invalid options or a size below 1x1.
ScaleSpacePlan make_plan(const DetectorOptions& options, int width, int height);

// Size of the Gaussian kernel OpenCV and libAKAZE use for sigma: ceil(2 * (1 + (sigma - 0.8) / 0.3)), odd.
int gaussian_kernel_size(float sigma);

// FED step sizes tau_j (Grewenig et al.) for one cycle of total time T with the stability limit tau_max:
// n = ceil(sqrt(3T/tau_max + 1/4) - 1/2) steps, tau_j = scale * tau_max/2 / cos^2(pi (2j+1) / (4n+2)),
// scaled so that they sum to T exactly, then reordered by the kappa cycle for numerical stability.
// Returns no steps for T <= 0.
std::vector<float> fed_step_sizes(double total_time, double tau_max, bool reorder = true);

}  // namespace kazeslam::scalespace
