// Synthetic test images with structure at several scales, deterministic for a seed.
#pragma once

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace kazeslam::test {

// Smoothed noise with a bright rectangle, a dark disc and a grid of small blobs: keypoints at every scale.
inline cv::Mat textured_image(int width, int height, int seed = 7) {
  cv::Mat1b image(height, width);
  cv::RNG rng(static_cast<uint64_t>(seed));
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 2.5);
  cv::rectangle(image, cv::Rect(width / 4, height / 4, width / 3, height / 3), cv::Scalar(230), cv::FILLED);
  cv::circle(image, cv::Point(width * 2 / 3, height / 2), height / 8, cv::Scalar(20), cv::FILLED);
  // At least one pixel apart, so that images under 7 pixels wide or 5 tall get their blobs too.
  const int row_step = std::max(1, height / 5);
  const int column_step = std::max(1, width / 7);
  for (int y = height / 10; y < height; y += row_step) {
    for (int x = width / 10; x < width; x += column_step) {
      cv::circle(image, cv::Point(x, y), 2 + (x + y) % 5, cv::Scalar((x * 7 + y * 3) % 2 ? 250 : 5), cv::FILLED);
    }
  }
  return image;
}

}  // namespace kazeslam::test
