// The detector as a cv::Feature2D, so that OpenCV code switches to it in one line:
//   cv::Ptr<cv::Feature2D> detector = kazeslam::scalespace::AkazeFeature2D::create();
#pragma once

#include <opencv2/features2d.hpp>

#include "kazeslam/scalespace/detector.hpp"

namespace kazeslam::scalespace {

class AkazeFeature2D : public cv::Feature2D {
 public:
  static cv::Ptr<AkazeFeature2D> create(const DetectorOptions& options = {}, BackendKind backend = BackendKind::Cpu,
                                        int threads = 0);

  // KeyPoint fields: pt, size (diameter), response, octave, class_id = evolution level, angle = 0.
  void detect(cv::InputArray image, std::vector<cv::KeyPoint>& keypoints, cv::InputArray mask = cv::noArray()) override;
  cv::String getDefaultName() const override { return "kazeslam.AKAZE"; }

  Detector& detector() { return detector_; }

 private:
  explicit AkazeFeature2D(Detector detector) : detector_(std::move(detector)) {}
  Detector detector_;
};

cv::KeyPoint to_cv(const Keypoint& keypoint);

}  // namespace kazeslam::scalespace
