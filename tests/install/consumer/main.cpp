#include <iostream>

#include <kazeslam/scalespace/feature2d.hpp>

int main() {
  cv::Mat1b image(240, 320, uchar{40});
  image(cv::Rect(150, 110, 20, 20)).setTo(220);
  kazeslam::scalespace::DetectorOptions options;
  options.border_margin = 0.0f;
  std::vector<cv::KeyPoint> keypoints;
  kazeslam::scalespace::AkazeFeature2D::create(options)->detect(image, keypoints);
  std::cout << keypoints.size() << " keypoints\n";
  return keypoints.empty() ? 1 : 0;
}
