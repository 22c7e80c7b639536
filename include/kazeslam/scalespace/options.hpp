// Options of the AKAZE nonlinear scale space and its detector, with AKAZE's defaults
// (../shared/docs/reference.md section 1; the same as OpenCV's cv::AKAZE and libAKAZE 1.5).
#pragma once

#include <cmath>
#include <string>
#include <string_view>

namespace kazeslam::scalespace {

// The conductivity g(|grad L_sigma|) of the Perona-Malik equation.
enum class Diffusivity {
  PeronaMalikG1,  // exp(-|g|^2 / k^2)
  PeronaMalikG2,  // 1 / (1 + |g|^2 / k^2), AKAZE's default
  Weickert,       // 1 - exp(-3.315 / (|g| / k)^8)
  Charbonnier,    // 1 / sqrt(1 + |g|^2 / k^2)
};

std::string_view to_string(Diffusivity diffusivity);
// Accepts "g1", "g2", "weickert", "charbonnier"; throws std::invalid_argument naming the value otherwise.
Diffusivity parse_diffusivity(std::string_view name);

struct DetectorOptions {
  int octaves = 4;
  int sublevels = 4;
  float sigma0 = 1.6f;
  Diffusivity diffusivity = Diffusivity::PeronaMalikG2;
  // Minimum scale-normalised Hessian determinant of a keypoint, on images scaled to [0, 1].
  float threshold = 0.001f;
  float contrast_percentile = 0.7f;
  int contrast_bins = 300;
  // The Hessian derivatives of a level with scale sigma use the kernel radius round(sigma * factor / 2^o).
  float derivative_factor = 1.5f;
  float fed_tau_max = 0.25f;
  bool subpixel = true;
  // Keypoints closer to a level's border than round(margin * s) + 1 level pixels are dropped
  // (s: the level's derivative radius). AKAZE keeps 10*sqrt(2) for its MLDB descriptor; the value 0 keeps
  // every pixel whose 3x3 neighbourhood lies inside the level.
  float border_margin = 10.0f * std::sqrt(2.0f);
  // 0 keeps every keypoint; otherwise the strongest max_keypoints by response.
  int max_keypoints = 0;

  // Throws std::invalid_argument naming the first option that is out of range or not finite.
  void validate() const;
};

}  // namespace kazeslam::scalespace
