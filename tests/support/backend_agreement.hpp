// Comparison of a backend with the reference backend, level by level and keypoint by keypoint, with
// the tolerances every fast backend is held to.
#pragma once

#include <algorithm>
#include <cstddef>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "kazeslam/scalespace/detector.hpp"
#include "support/keypoint_matching.hpp"
#include "support/test_data.hpp"

namespace kazeslam::test {

// Tolerances. The backends compute in float32 but associate the sums differently (the cpu backend
// filters vertically first and uses fused multiply-adds), which changes results by a few ulp per
// operation. The FED scheme is a contraction (maximum principle, tau <= 0.25), so rounding differences
// do not grow over its 166 steps: the evolved images, in [0, 1], agree to about 1e-6 and we allow 2e-5.
// The response is a product of second derivatives, so its error is relative to the largest response
// of the level; we allow 1e-4 of it. Keypoints: the criteria of the issue.
constexpr double kEvolvedTolerance = 2e-5;
constexpr double kResponseRelativeTolerance = 1e-4;

inline void expect_levels_agree(const scalespace::Detector& tested, const scalespace::Detector& reference) {
  ASSERT_EQ(tested.plan()->level_count(), reference.plan()->level_count());
  EXPECT_NEAR(tested.backend().contrast_factor(), reference.backend().contrast_factor(),
              1e-5 * reference.backend().contrast_factor());
  for (std::size_t i = 0; i < tested.plan()->level_count(); ++i) {
    const scalespace::LevelImages& a = tested.backend().level(i);
    const scalespace::LevelImages& b = reference.backend().level(i);
    EXPECT_LE(cv::norm(a.smoothed, b.smoothed, cv::NORM_INF), kEvolvedTolerance) << "smoothed, level " << i;
    EXPECT_LE(cv::norm(a.evolved, b.evolved, cv::NORM_INF), kEvolvedTolerance) << "evolved, level " << i;
    const double scale = std::max(1e-12, cv::norm(b.response, cv::NORM_INF));
    EXPECT_LE(cv::norm(a.response, b.response, cv::NORM_INF) / scale, kResponseRelativeTolerance)
        << "response, level " << i;
  }
}

inline void expect_keypoints_agree(const scalespace::Keypoints& tested, const scalespace::Keypoints& reference) {
  const double recall = fraction_found(points_of(reference), points_of(tested), 0.5f, true);
  EXPECT_GE(recall, 0.99) << "reference " << reference.size() << ", tested " << tested.size();
  EXPECT_LE(relative_difference(tested.size(), reference.size()), 0.01)
      << "reference " << reference.size() << ", tested " << tested.size();
}

// Bit-identical keypoint lists (position, response, level).
inline bool identical(const scalespace::Keypoints& a, const scalespace::Keypoints& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].response != b[i].response || a[i].level != b[i].level) {
      return false;
    }
  }
  return true;
}

// Bit-identical level images (evolved, smoothed, response) of two detectors' last detections.
inline void expect_identical_levels(const scalespace::Detector& a, const scalespace::Detector& b) {
  ASSERT_EQ(a.plan()->level_count(), b.plan()->level_count());
  for (std::size_t i = 0; i < a.plan()->level_count(); ++i) {
    const scalespace::LevelImages& x = a.backend().level(i);
    const scalespace::LevelImages& y = b.backend().level(i);
    EXPECT_EQ(cv::norm(x.evolved, y.evolved, cv::NORM_INF), 0.0) << "level " << i << ", evolved";
    EXPECT_EQ(cv::norm(x.smoothed, y.smoothed, cv::NORM_INF), 0.0) << "level " << i << ", smoothed";
    EXPECT_EQ(cv::norm(x.response, y.response, cv::NORM_INF), 0.0) << "level " << i << ", response";
  }
}

}  // namespace kazeslam::test
