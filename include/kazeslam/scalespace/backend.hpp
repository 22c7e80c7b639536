// The interface every scale-space backend implements: execute a ScaleSpacePlan on one image, expose
// the levels it computed, and list each level's response maxima. Selection across levels and sub-pixel
// refinement are shared by all backends (kazeslam/scalespace/extrema.hpp).
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "kazeslam/scalespace/plan.hpp"

namespace kazeslam::scalespace {

// The images one level of the evolution keeps, all of the level's size.
struct LevelImages {
  cv::Mat1f evolved;   // L_i: the nonlinear diffusion at evolution time t_i
  cv::Mat1f smoothed;  // Gaussian (sigma 1) of the image the level's diffusion started from
  cv::Mat1f response;  // scale-normalised Hessian determinant of `smoothed`
};

// A pixel whose response is above the threshold and strictly above its 8 neighbours.
struct Candidate {
  int x = 0;
  int y = 0;
  float response = 0.0f;
};

// Milliseconds spent in each stage of the last computation.
struct StageTimes {
  double contrast = 0;      // contrast factor k
  double smoothing = 0;     // Gaussian of each level and octave halving
  double conductivity = 0;  // Scharr gradients and g(|grad|)
  double diffusion = 0;     // FED steps
  double hessian = 0;       // determinant of the Hessian
  double candidates = 0;    // thresholded 3x3 maxima
  double selection = 0;     // suppression across levels and sub-pixel refinement
  double total() const {
    return contrast + smoothing + conductivity + diffusion + hessian + candidates + selection;
  }
};

enum class BackendKind { Reference, Cpu };

std::string_view to_string(BackendKind kind);
BackendKind parse_backend(std::string_view name);  // "reference" | "cpu"; throws std::invalid_argument

class ScaleSpaceBackend {
 public:
  virtual ~ScaleSpaceBackend() = default;
  virtual BackendKind kind() const = 0;

  // Builds every level of `plan` from `image` (plan.width x plan.height, values in [0, 1]).
  // Buffers are allocated on the first call for a plan geometry and reused afterwards.
  virtual void compute(const ScaleSpacePlan& plan, const cv::Mat1f& image, StageTimes& times) = 0;

  // The maxima of each level's response inside its border, in raster order.
  virtual void find_candidates(const ScaleSpacePlan& plan, std::vector<std::vector<Candidate>>& per_level,
                               StageTimes& times) const = 0;

  virtual const LevelImages& level(std::size_t index) const = 0;
  virtual float contrast_factor() const = 0;
};

// A new backend of that kind. Parallel backends use the TBB arena they are called from.
std::unique_ptr<ScaleSpaceBackend> make_backend(BackendKind kind);

// The SIMD instruction set the cpu backend dispatches to on this CPU ("AVX3", "AVX2", "NEON", ...).
const char* cpu_simd_target();

}  // namespace kazeslam::scalespace
