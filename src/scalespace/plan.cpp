#include "kazeslam/scalespace/plan.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace kazeslam::scalespace {

namespace {

bool is_prime(int n) {
  if (n < 2) return false;
  for (int d = 2; d * d <= n; ++d) {
    if (n % d == 0) return false;
  }
  return true;
}

// Level sizes below these stop the octave sequence (octave 0 always exists).
constexpr int kMinOctaveWidth = 80;
constexpr int kMinOctaveHeight = 40;

}  // namespace

int gaussian_kernel_size(float sigma) {
  const int size = static_cast<int>(std::ceil(2.0f * (1.0f + (sigma - 0.8f) / 0.3f)));
  return std::max(1, size | 1);
}

std::vector<float> fed_step_sizes(double total_time, double tau_max, bool reorder) {
  if (!(total_time > 0.0)) return {};
  const int n = static_cast<int>(std::ceil(std::sqrt(3.0 * total_time / tau_max + 0.25) - 0.5 - 1e-8));
  const double scale = 3.0 * total_time / (tau_max * n * (n + 1));
  const double c = 1.0 / (4.0 * n + 2.0);

  std::vector<double> taus(n);
  for (int j = 0; j < n; ++j) {
    const double cosine = std::cos(std::numbers::pi * (2.0 * j + 1.0) * c);
    taus[j] = scale * tau_max / 2.0 / (cosine * cosine);
  }

  std::vector<float> steps(n);
  if (!reorder) {
    for (int j = 0; j < n; ++j) steps[j] = static_cast<float>(taus[j]);
    return steps;
  }
  // Kappa cycle: visit the indices kappa*k mod p (p the first prime above n), skipping those >= n.
  const int kappa = n / 2;
  int prime = n + 1;
  while (!is_prime(prime)) ++prime;
  for (int l = 0, k = 0; l < n; ++l) {
    int index = 0;
    do {
      index = (k++ * kappa) % prime;
    } while (index >= n);
    steps[l] = static_cast<float>(taus[index]);
  }
  return steps;
}

ScaleSpacePlan make_plan(const DetectorOptions& options, int width, int height) {
  options.validate();
  if (width < 1 || height < 1) {
    throw std::invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " is empty");
  }
  ScaleSpacePlan plan;
  plan.options = options;
  plan.width = width;
  plan.height = height;
  plan.base_kernel_size = gaussian_kernel_size(options.sigma0);

  for (int octave = 0; octave < options.octaves; ++octave) {
    const int level_width = static_cast<int>(width / std::ldexp(1.0, octave));
    const int level_height = static_cast<int>(height / std::ldexp(1.0, octave));
    if (octave > 0 && (level_width < kMinOctaveWidth || level_height < kMinOctaveHeight)) break;
    const float octave_scale = std::ldexp(1.0f, octave);
    for (int sublevel = 0; sublevel < options.sublevels; ++sublevel) {
      LevelGeometry level;
      level.octave = octave;
      level.sublevel = sublevel;
      level.width = level_width;
      level.height = level_height;
      level.octave_scale = octave_scale;
      level.sigma = options.sigma0 *
                    std::pow(2.0f, static_cast<float>(sublevel) / static_cast<float>(options.sublevels) +
                                       static_cast<float>(octave));
      level.evolution_time = 0.5f * level.sigma * level.sigma;
      level.derivative_radius =
          std::max(1, static_cast<int>(std::lround(level.sigma * options.derivative_factor / octave_scale)));
      level.border =
          static_cast<int>(std::lround(options.border_margin * static_cast<float>(level.derivative_radius))) + 1;
      plan.levels.push_back(level);
    }
  }
  for (std::size_t i = 1; i < plan.levels.size(); ++i) {
    const double dt = static_cast<double>(plan.levels[i].evolution_time) - plan.levels[i - 1].evolution_time;
    plan.fed_steps.push_back(fed_step_sizes(dt, options.fed_tau_max, true));
  }
  return plan;
}

}  // namespace kazeslam::scalespace
