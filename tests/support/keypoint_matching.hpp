// Comparison of keypoint sets: the fraction of one set that has a partner in the other within a distance.
#pragma once

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "kazeslam/scalespace/keypoint.hpp"

namespace kazeslam::test {

struct PointAt {
  float x, y;
  int level;
};

inline std::vector<PointAt> points_of(const scalespace::Keypoints& keypoints) {
  std::vector<PointAt> out;
  for (const auto& kp : keypoints) out.push_back({kp.x, kp.y, kp.level});
  return out;
}

inline std::vector<PointAt> points_of(const std::vector<cv::KeyPoint>& keypoints) {
  std::vector<PointAt> out;
  for (const auto& kp : keypoints) out.push_back({kp.pt.x, kp.pt.y, kp.class_id});
  return out;
}

// Fraction of `wanted` with a point of `found` within `radius` px (and on the same level if asked).
inline double fraction_found(const std::vector<PointAt>& wanted, const std::vector<PointAt>& found, float radius,
                             bool same_level) {
  if (wanted.empty()) return 1.0;
  std::size_t hits = 0;
  for (const PointAt& w : wanted) {
    for (const PointAt& f : found) {
      if (same_level && f.level != w.level) continue;
      if (std::hypot(f.x - w.x, f.y - w.y) <= radius) {
        ++hits;
        break;
      }
    }
  }
  return static_cast<double>(hits) / static_cast<double>(wanted.size());
}

inline double relative_difference(std::size_t a, std::size_t b) {
  return std::fabs(static_cast<double>(a) - static_cast<double>(b)) / std::max<double>(1.0, static_cast<double>(b));
}

}  // namespace kazeslam::test
