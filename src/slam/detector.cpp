// AKAZE (this library) and OpenCV's FAST, ORB and Harris behind slam::Detector.
#include "kazeslam/slam/detector.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include <opencv2/features2d.hpp>

#include "kazeslam/scalespace/detector.hpp"
#include "kazeslam/scalespace/feature2d.hpp"

namespace kazeslam::slam {

namespace {

constexpr std::array<std::string_view, 4> kNames = {"akaze", "fast", "orb", "harris"};

void keep_strongest(std::vector<cv::KeyPoint>& keypoints, int count) {
  if (count <= 0 || keypoints.size() <= static_cast<std::size_t>(count)) return;
  std::nth_element(keypoints.begin(), keypoints.begin() + count, keypoints.end(),
                   [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  keypoints.resize(static_cast<std::size_t>(count));
}

class AkazeDetector final : public Detector {
 public:
  explicit AkazeDetector(const DetectorSettings& settings)
      : detector_(options(settings), settings.akaze_backend, settings.threads) {}

  std::vector<cv::KeyPoint> detect(const cv::Mat& grey) override {
    std::vector<cv::KeyPoint> out;
    for (const scalespace::Keypoint& keypoint : detector_.detect(grey)) out.push_back(scalespace::to_cv(keypoint));
    return out;
  }
  std::string_view name() const override { return kNames[0]; }

 private:
  static scalespace::DetectorOptions options(const DetectorSettings& settings) {
    scalespace::DetectorOptions options;
    options.subpixel = false;
    options.border_margin = 0.0f;
    options.max_keypoints = settings.max_keypoints;
    return options;
  }
  scalespace::Detector detector_;
};

// An OpenCV detector, capped to the strongest keypoints.
class OpenCvDetector final : public Detector {
 public:
  OpenCvDetector(std::string_view name, cv::Ptr<cv::Feature2D> detector, int max_keypoints)
      : name_(name), detector_(std::move(detector)), max_keypoints_(max_keypoints) {}

  std::vector<cv::KeyPoint> detect(const cv::Mat& grey) override {
    std::vector<cv::KeyPoint> keypoints;
    detector_->detect(grey, keypoints);
    keep_strongest(keypoints, max_keypoints_);
    return keypoints;
  }
  std::string_view name() const override { return name_; }

 private:
  std::string_view name_;
  cv::Ptr<cv::Feature2D> detector_;
  int max_keypoints_;
};

}  // namespace

std::span<const std::string_view> detector_names() { return kNames; }

std::unique_ptr<Detector> make_detector(std::string_view name, const DetectorSettings& settings) {
  const int count = settings.max_keypoints;
  if (name == kNames[0]) return std::make_unique<AkazeDetector>(settings);
  if (name == kNames[1]) return std::make_unique<OpenCvDetector>(kNames[1], cv::FastFeatureDetector::create(), count);
  if (name == kNames[2]) return std::make_unique<OpenCvDetector>(kNames[2], cv::ORB::create(count), count);
  if (name == kNames[3]) {
    // Quality 0.01 and distance 10 px: OpenCV's usual Harris settings; the response is the corner quality.
    return std::make_unique<OpenCvDetector>(
        kNames[3], cv::GFTTDetector::create(count, 0.01, 10.0, 3, /*useHarrisDetector=*/true), count);
  }
  std::string known;
  for (const std::string_view n : kNames) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown detector '" + std::string(name) + "' (expected one of " + known + ")");
}

}  // namespace kazeslam::slam
