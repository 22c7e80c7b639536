#include "options_cli.hpp"

namespace kazeslam::cli {

void DetectorOptionsCli::add_to(CLI::App& command) {
  auto* group = command.add_option_group("Scale space", "AKAZE nonlinear scale-space parameters");
  group->add_option("--octaves", options.octaves, "Number of octaves")->capture_default_str();
  group->add_option("--sublevels", options.sublevels, "Sublevels per octave")->capture_default_str();
  group->add_option("--sigma0", options.sigma0, "Base scale (pixels)")->capture_default_str();
  group->add_option("--diffusivity", diffusivity_name, "g1 | g2 | weickert | charbonnier")->capture_default_str();
  group->add_option("--threshold", options.threshold, "Detector threshold on the Hessian response")
      ->capture_default_str();
  group->add_option("--contrast-percentile", options.contrast_percentile, "Percentile of the contrast factor")
      ->capture_default_str();
  group->add_option("--contrast-bins", options.contrast_bins, "Histogram bins of the contrast factor")
      ->capture_default_str();
  group->add_option("--derivative-factor", options.derivative_factor, "Derivative kernel radius per sigma")
      ->capture_default_str();
  group->add_option("--fed-tau-max", options.fed_tau_max, "FED stability limit")->capture_default_str();
  group->add_option("--border-margin", options.border_margin,
                    "Keypoint border in derivative radii (AKAZE: 10*sqrt(2) for its descriptor)")
      ->capture_default_str();
  group->add_option("--max-keypoints", options.max_keypoints, "Keep the strongest N (0: all)")->capture_default_str();
  group->add_flag("--no-subpixel", no_subpixel, "Skip the sub-pixel refinement");
}

scalespace::DetectorOptions DetectorOptionsCli::finish() const {
  scalespace::DetectorOptions result = options;
  result.diffusivity = scalespace::parse_diffusivity(diffusivity_name);
  result.subpixel = !no_subpixel;
  result.validate();
  return result;
}

}  // namespace kazeslam::cli
