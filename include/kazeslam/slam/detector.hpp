// The keypoint detectors the tracker can initialise features from, behind one small interface: this
// library's AKAZE (kazeslam::scalespace) and OpenCV's FAST, ORB and Harris (GFTT), made by name.
#pragma once

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "kazeslam/scalespace/backend.hpp"

namespace kazeslam::slam {

class Detector {
 public:
  virtual ~Detector() = default;
  // Keypoints of a grey 8-bit image with a response that ranks them (larger is stronger).
  virtual std::vector<cv::KeyPoint> detect(const cv::Mat& grey) = 0;
  virtual std::string_view name() const = 0;
};

struct DetectorSettings {
  scalespace::BackendKind akaze_backend = scalespace::BackendKind::Cpu;
  int threads = 1;           // AKAZE's TBB arena; 0 uses every core
  int max_keypoints = 1000;  // the strongest ones (ORB and Harris need a count; AKAZE and FAST are capped)
};

// "akaze", "fast", "orb", "harris". AKAZE runs with the library's defaults except no sub-pixel refinement
// and a border of 1 level pixel (the paper: no descriptor, patches are correlated instead). Throws
// std::invalid_argument listing the names for any other name.
std::unique_ptr<Detector> make_detector(std::string_view name, const DetectorSettings& settings = {});
std::span<const std::string_view> detector_names();

}  // namespace kazeslam::slam
