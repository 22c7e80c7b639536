#include "kazeslam/scalespace/feature2d.hpp"

namespace kazeslam::scalespace {

cv::Ptr<AkazeFeature2D> AkazeFeature2D::create(const DetectorOptions& options, BackendKind backend, int threads) {
  return cv::Ptr<AkazeFeature2D>(new AkazeFeature2D(Detector(options, backend, threads)));
}

void AkazeFeature2D::detect(cv::InputArray image, std::vector<cv::KeyPoint>& keypoints, cv::InputArray mask) {
  const Keypoints found = detector_.detect(image.getMat(), mask.getMat());
  keypoints.clear();
  keypoints.reserve(found.size());
  for (const Keypoint& kp : found) keypoints.push_back(to_cv(kp));
}

cv::KeyPoint to_cv(const Keypoint& keypoint) {
  return cv::KeyPoint(keypoint.x, keypoint.y, keypoint.size, 0.0f, keypoint.response, keypoint.octave, keypoint.level);
}

}  // namespace kazeslam::scalespace
