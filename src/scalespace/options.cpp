#include "kazeslam/scalespace/options.hpp"

#include <sstream>
#include <stdexcept>

namespace kazeslam::scalespace {

std::string_view to_string(Diffusivity diffusivity) {
  switch (diffusivity) {
    case Diffusivity::PeronaMalikG1: return "g1";
    case Diffusivity::PeronaMalikG2: return "g2";
    case Diffusivity::Weickert: return "weickert";
    case Diffusivity::Charbonnier: return "charbonnier";
  }
  return "unknown";
}

Diffusivity parse_diffusivity(std::string_view name) {
  for (Diffusivity d : {Diffusivity::PeronaMalikG1, Diffusivity::PeronaMalikG2, Diffusivity::Weickert,
                        Diffusivity::Charbonnier}) {
    if (name == to_string(d)) return d;
  }
  throw std::invalid_argument("unknown diffusivity '" + std::string(name) +
                              "' (expected g1, g2, weickert or charbonnier)");
}

namespace {

template <typename T>
void require(bool ok, const char* option, T value, const char* expectation) {
  if (ok) return;
  std::ostringstream message;
  message << "invalid detector option " << option << " = " << value << ": " << expectation;
  throw std::invalid_argument(message.str());
}

}  // namespace

void DetectorOptions::validate() const {
  require(octaves >= 1 && octaves <= 12, "octaves", octaves, "expected 1..12");
  require(sublevels >= 1 && sublevels <= 16, "sublevels", sublevels, "expected 1..16");
  require(std::isfinite(sigma0) && sigma0 > 0.0f && sigma0 <= 32.0f, "sigma0", sigma0, "expected 0 < sigma0 <= 32");
  require(std::isfinite(threshold) && threshold > 0.0f, "threshold", threshold, "expected a finite value > 0");
  require(std::isfinite(contrast_percentile) && contrast_percentile > 0.0f && contrast_percentile < 1.0f,
          "contrast_percentile", contrast_percentile, "expected 0 < p < 1");
  require(contrast_bins >= 3 && contrast_bins <= 1 << 20, "contrast_bins", contrast_bins, "expected 3..2^20");
  require(std::isfinite(derivative_factor) && derivative_factor > 0.0f && derivative_factor <= 16.0f,
          "derivative_factor", derivative_factor, "expected 0 < factor <= 16");
  require(std::isfinite(fed_tau_max) && fed_tau_max > 0.0f && fed_tau_max <= 0.25f, "fed_tau_max", fed_tau_max,
          "expected 0 < tau_max <= 0.25 (the stability limit of the explicit 4-neighbour scheme)");
  require(std::isfinite(border_margin) && border_margin >= 0.0f && border_margin <= 64.0f, "border_margin",
          border_margin, "expected 0..64");
  require(max_keypoints >= 0, "max_keypoints", max_keypoints, "expected >= 0 (0: no limit)");
}

}  // namespace kazeslam::scalespace
