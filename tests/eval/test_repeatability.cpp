// The repeatability protocol: overlap errors against closed forms and a dense grid, the common-part and
// one-to-one rules on synthetic keypoints, the homography reader's errors, and AKAZE on the graf pair.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>

#include "kazeslam/eval/repeatability.hpp"
#include "support/test_data.hpp"

namespace kazeslam::eval {
namespace {

constexpr double kPi = std::numbers::pi;

Ellipse circle(double x, double y, double radius) { return {{x, y}, cv::Matx22d::eye() * radius}; }

// Overlap error of two equal discs whose centres are `distance` apart (the lens area in closed form).
double equal_discs_error(double radius, double distance) {
  const double half = distance / (2.0 * radius);
  const double lens = 2.0 * radius * radius * std::acos(half) - 0.5 * distance * std::sqrt(4.0 * radius * radius - distance * distance);
  return 1.0 - lens / (2.0 * kPi * radius * radius - lens);
}

bool inside(const Ellipse& e, double x, double y) {
  const cv::Vec2d u = e.shape.inv() * cv::Vec2d(x - e.centre.x, y - e.centre.y);
  return u.dot(u) <= 1.0;
}

// Overlap error by counting the centres of a grid x grid raster over both regions' bounding box.
double grid_overlap_error(const Ellipse& a, const Ellipse& b, int grid) {
  const auto extent = [](const Ellipse& e) {
    return cv::Vec2d(std::hypot(e.shape(0, 0), e.shape(0, 1)), std::hypot(e.shape(1, 0), e.shape(1, 1)));
  };
  const cv::Vec2d ea = extent(a);
  const cv::Vec2d eb = extent(b);
  const double x0 = std::min(a.centre.x - ea[0], b.centre.x - eb[0]);
  const double x1 = std::max(a.centre.x + ea[0], b.centre.x + eb[0]);
  const double y0 = std::min(a.centre.y - ea[1], b.centre.y - eb[1]);
  const double y1 = std::max(a.centre.y + ea[1], b.centre.y + eb[1]);
  long both = 0;
  long either = 0;
  for (int iy = 0; iy < grid; ++iy) {
    const double y = y0 + (y1 - y0) * (iy + 0.5) / grid;
    for (int ix = 0; ix < grid; ++ix) {
      const double x = x0 + (x1 - x0) * (ix + 0.5) / grid;
      const bool in_a = inside(a, x, y);
      const bool in_b = inside(b, x, y);
      both += in_a && in_b;
      either += in_a || in_b;
    }
  }
  return 1.0 - static_cast<double>(both) / static_cast<double>(either);
}

TEST(OverlapError, IdenticalCirclesHaveNoError) {
  EXPECT_NEAR(overlap_error(circle(10, 20, 5), circle(10, 20, 5)), 0.0, 1e-12);
}

TEST(OverlapError, ConcentricCirclesOfRadiiRAnd2R) {
  // intersection π r², union π (2r)²: 1 - 1/4
  EXPECT_NEAR(overlap_error(circle(0, 0, 3), circle(0, 0, 6)), 0.75, 1e-12);
  EXPECT_NEAR(overlap_error(circle(0, 0, 6), circle(0, 0, 3)), 0.75, 1e-12);
}

TEST(OverlapError, DisjointCirclesHaveFullError) {
  EXPECT_DOUBLE_EQ(overlap_error(circle(0, 0, 3), circle(7, 0, 3)), 1.0);
  EXPECT_DOUBLE_EQ(overlap_error(circle(0, 0, 3), circle(6.5, 0.5, 3)), 1.0);
}

TEST(OverlapError, OffsetEqualCirclesMatchTheLensArea) {
  for (const double distance : {0.1, 3.0, 10.0, 29.0, 59.0}) {
    EXPECT_NEAR(overlap_error(circle(0, 0, 30), circle(distance, 0, 30)), equal_discs_error(30, distance), 1e-9)
        << "distance " << distance;
  }
}

TEST(OverlapError, CrossedConcentricEllipses) {
  // x²/a² + y²/b² <= 1 and x²/b² + y²/a² <= 1 (a > b) intersect in 4ab·atan(b/a); each has area πab.
  const double a = 2.0;
  const double b = 1.0;
  const double intersection = 4.0 * a * b * std::atan(b / a);
  const double expected = 1.0 - intersection / (2.0 * kPi * a * b - intersection);
  const Ellipse wide{{5, 5}, cv::Matx22d(a, 0, 0, b)};
  const Ellipse tall{{5, 5}, cv::Matx22d(b, 0, 0, a)};
  EXPECT_NEAR(overlap_error(wide, tall), expected, 1e-9);  // 0.5812...
  EXPECT_NEAR(overlap_error(tall, wide), expected, 1e-9);
}

TEST(OverlapError, EllipseInsideCircle) {
  const Ellipse inner{{1, 0}, cv::Matx22d(2, 1, 0, 1)};  // det 2: area 2π, fits in the radius-5 disc
  EXPECT_NEAR(overlap_error(circle(0, 0, 5), inner), 1.0 - 2.0 / 25.0, 1e-12);
}

TEST(OverlapError, IsContinuousThroughTangency) {
  // An ellipse of semi-axes 0.5, 0.3 touching the unit circle from inside at (1, 0), then pushed through it:
  // the error must move continuously from 1 - 0.15 (the area ratio), not jump when the crossings appear.
  const Ellipse disc = circle(0, 0, 1);
  const auto pushed = [](double by) { return Ellipse{{0.5 + by, 0}, cv::Matx22d(0.5, 0, 0, 0.3)}; };
  EXPECT_NEAR(overlap_error(disc, pushed(0.0)), 0.85, 1e-12);
  EXPECT_NEAR(overlap_error(disc, pushed(-1e-3)), 0.85, 1e-12);
  EXPECT_NEAR(overlap_error(disc, pushed(1e-6)), 0.85, 1e-8);
  EXPECT_NEAR(overlap_error(disc, pushed(1e-4)), 0.85, 1e-5);
  EXPECT_GT(overlap_error(disc, pushed(1e-4)), overlap_error(disc, pushed(1e-6)));
  // Externally tangent: no overlap; pushed in by 1e-6, a sliver.
  EXPECT_DOUBLE_EQ(overlap_error(disc, Ellipse{{1.5, 0}, cv::Matx22d(0.5, 0, 0, 0.3)}), 1.0);
  EXPECT_NEAR(overlap_error(disc, Ellipse{{1.5 - 1e-6, 0}, cv::Matx22d(0.5, 0, 0, 0.3)}), 1.0, 1e-8);
}

TEST(OverlapError, ReflectedShapeIsTheSameRegion) {
  const Ellipse e{{0.5, 0.2}, cv::Matx22d(1.5, 0.3, -0.2, 0.8)};
  const Ellipse reflected{e.centre, e.shape * cv::Matx22d(1, 0, 0, -1)};
  EXPECT_NEAR(overlap_error(circle(0, 0, 1), e), overlap_error(circle(0, 0, 1), reflected), 1e-12);
}

TEST(OverlapError, AgreesWithADenseGridOnRandomPairs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 25; ++trial) {
    const Ellipse a{{unit(rng), unit(rng)}, cv::Matx22d(1.0 + 0.5 * unit(rng), 0.4 * unit(rng), 0.4 * unit(rng), 1.0 + 0.5 * unit(rng))};
    const Ellipse b{{unit(rng), unit(rng)}, cv::Matx22d(1.0 + 0.5 * unit(rng), 0.4 * unit(rng), 0.4 * unit(rng), 1.0 + 0.5 * unit(rng))};
    // 1200² samples: the raster's own error is a few 1e-4
    EXPECT_NEAR(overlap_error(a, b), grid_overlap_error(a, b, 1200), 2e-3) << "trial " << trial;
    EXPECT_NEAR(overlap_error(a, b), overlap_error(b, a), 1e-9) << "trial " << trial;
  }
}

TEST(OverlapError, IsInvariantUnderAffineMaps) {
  const Ellipse a{{0, 0}, cv::Matx22d(3, 1, 0, 2)};
  const Ellipse b{{1, 1}, cv::Matx22d(2, 0, 1, 2)};
  const cv::Matx22d map(0.7, -1.2, 0.4, 1.1);
  const cv::Point2d shift(40, -7);
  const auto transformed = [&](const Ellipse& e) {
    const cv::Vec2d c = map * cv::Vec2d(e.centre.x, e.centre.y);
    return Ellipse{cv::Point2d(c[0], c[1]) + shift, map * e.shape};
  };
  EXPECT_NEAR(overlap_error(a, b), overlap_error(transformed(a), transformed(b)), 1e-9);
}

TEST(OverlapError, RejectsDegenerateRegions) {
  EXPECT_THROW(overlap_error(circle(0, 0, 1), Ellipse{{0, 0}, cv::Matx22d(1, 2, 2, 4)}), std::invalid_argument);
  EXPECT_THROW(overlap_error(circle(0, 0, NAN), circle(0, 0, 1)), std::invalid_argument);
}

std::vector<cv::KeyPoint> random_keypoints(int count, cv::Size image, float min_size, float max_size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(0.0f, static_cast<float>(image.width - 1));
  std::uniform_real_distribution<float> y(0.0f, static_cast<float>(image.height - 1));
  std::uniform_real_distribution<float> size(min_size, max_size);
  std::vector<cv::KeyPoint> keypoints;
  for (int i = 0; i < count; ++i) keypoints.emplace_back(x(rng), y(rng), size(rng));
  return keypoints;
}

// The homography at a point: the mapped point and the Jacobian there (its local affine approximation).
std::pair<cv::Point2d, cv::Matx22d> local_affine(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  const double x = q[0] / q[2];
  const double y = q[1] / q[2];
  return {{x, y},
          cv::Matx22d(h(0, 0) - x * h(2, 0), h(0, 1) - x * h(2, 1), h(1, 0) - y * h(2, 0), h(1, 1) - y * h(2, 1)) *
              (1.0 / q[2])};
}

// The keypoints as a perfect covariant detector would find them in image 2: centres through H, diameters
// scaled by the local scale change sqrt|det J|.
std::vector<cv::KeyPoint> transformed(const std::vector<cv::KeyPoint>& keypoints, const cv::Matx33d& h) {
  std::vector<cv::KeyPoint> out;
  for (const cv::KeyPoint& kp : keypoints) {
    const auto [centre, jacobian] = local_affine(h, cv::Point2d(kp.pt));
    const double scale = std::sqrt(std::abs(cv::determinant(jacobian)));
    out.emplace_back(cv::Point2f(centre), static_cast<float>(kp.size * scale));
  }
  return out;
}

// The protocol without any prefilter: every pair through the public overlap_error, then the greedy matching.
RepeatabilityResult all_pairs_repeatability(const std::vector<cv::KeyPoint>& keypoints1,
                                            const std::vector<cv::KeyPoint>& keypoints2, const cv::Matx33d& h,
                                            cv::Size size1, cv::Size size2) {
  const auto inside_image = [](const Ellipse& e, cv::Size size) {
    const double half_width = std::hypot(e.shape(0, 0), e.shape(0, 1));
    const double half_height = std::hypot(e.shape(1, 0), e.shape(1, 1));
    return e.centre.x - half_width >= 0 && e.centre.x + half_width <= size.width - 1 &&
           e.centre.y - half_height >= 0 && e.centre.y + half_height <= size.height - 1;
  };
  // Regions in image 1: circles of image 1, and ellipses mapped back from image 2.
  const auto common_part = [&](const std::vector<cv::KeyPoint>& keypoints, const cv::Matx33d& to_other,
                               cv::Size own, cv::Size other, bool map_back) {
    std::vector<Ellipse> regions;
    for (const cv::KeyPoint& kp : keypoints) {
      const Ellipse region = circle(kp.pt.x, kp.pt.y, 0.5 * kp.size);
      const auto [centre, jacobian] = local_affine(to_other, region.centre);
      const Ellipse mapped{centre, jacobian * region.shape};
      if (inside_image(region, own) && inside_image(mapped, other)) regions.push_back(map_back ? mapped : region);
    }
    return regions;
  };
  const std::vector<Ellipse> regions1 = common_part(keypoints1, h, size1, size2, false);
  const std::vector<Ellipse> regions2 = common_part(keypoints2, h.inv(), size2, size1, true);
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < regions1.size(); ++i) {
    const double scale = 30.0 / regions1[i].shape(0, 0);
    for (std::size_t j = 0; j < regions2.size(); ++j) {
      const double error = overlap_error({regions1[i].centre, regions1[i].shape * scale},
                                         {regions2[j].centre, regions2[j].shape * scale});
      if (error < 0.4) candidates.emplace_back(error, i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> used1(regions1.size()), used2(regions2.size());
  RepeatabilityResult result;
  result.n1 = static_cast<int>(regions1.size());
  result.n2 = static_cast<int>(regions2.size());
  for (const auto& [error, i, j] : candidates) {
    if (used1[i] || used2[j]) continue;
    used1[i] = used2[j] = true;
    ++result.correspondences;
  }
  return result;
}

TEST(Repeatability, IdentityWithIdenticalKeypointsIsOne) {
  const cv::Size image(640, 480);
  const std::vector<cv::KeyPoint> keypoints = random_keypoints(300, image, 4, 40, 1);
  const RepeatabilityResult result = repeatability(keypoints, keypoints, cv::Matx33d::eye(), image, image);
  EXPECT_GT(result.n1, 200);  // some are dropped: their circle crosses the border
  EXPECT_EQ(result.n1, result.n2);
  EXPECT_EQ(result.correspondences, result.n1);
  EXPECT_DOUBLE_EQ(result.repeatability, 1.0);
}

TEST(Repeatability, ScalingAndTranslationWithCovariantKeypointsIsOne) {
  const cv::Size image1(400, 300);
  const cv::Size image2(900, 700);
  const cv::Matx33d h(2.0, 0, 35, 0, 2.0, -12, 0, 0, 1);
  const std::vector<cv::KeyPoint> keypoints1 = random_keypoints(200, image1, 3, 20, 2);
  const RepeatabilityResult result = repeatability(keypoints1, transformed(keypoints1, h), h, image1, image2);
  EXPECT_GT(result.n1, 100);
  EXPECT_EQ(result.correspondences, std::min(result.n1, result.n2));
  EXPECT_DOUBLE_EQ(result.repeatability, 1.0);
}

TEST(Repeatability, PerspectiveWithCovariantKeypointsIsOne) {
  // graf H1to2p: circles mapped back become ellipses of aspect about 1.2, well within a 40% overlap error
  const cv::Matx33d h(0.87976964, 0.31245438, -39.430589, -0.18389418, 0.93847198, 153.15784, 1.9641425e-04,
                      -1.6015275e-05, 1.0);
  const cv::Size image(800, 640);
  const std::vector<cv::KeyPoint> keypoints1 = random_keypoints(500, image, 3, 30, 3);
  const RepeatabilityResult result = repeatability(keypoints1, transformed(keypoints1, h), h, image, image);
  EXPECT_GT(result.n1, 250);
  EXPECT_EQ(result.correspondences, std::min(result.n1, result.n2));
}

TEST(Repeatability, OnlyCountsPointsInTheCommonPart) {
  const cv::Size image(200, 200);
  const cv::Matx33d shift_right(1, 0, 100, 0, 1, 0, 0, 0, 1);
  const std::vector<cv::KeyPoint> keypoints1 = {
      {50, 100, 10},   // maps to (150, 100): counted, corresponds
      {150, 100, 10},  // maps to (250, 100), outside image 2
      {3, 100, 10},    // its circle crosses the border of image 1
      {96, 60, 10},    // maps to (196, 60): its circle crosses the border of image 2
  };
  const std::vector<cv::KeyPoint> keypoints2 = {
      {150, 100, 10},  // the image of keypoints1[0]
      {20, 100, 10},   // maps back to (-80, 100), outside image 1
      {150, 197, 10},  // its circle crosses the border of image 2
  };
  const RepeatabilityResult result = repeatability(keypoints1, keypoints2, shift_right, image, image);
  EXPECT_EQ(result.n1, 1);
  EXPECT_EQ(result.n2, 1);
  EXPECT_EQ(result.correspondences, 1);
  EXPECT_DOUBLE_EQ(result.repeatability, 1.0);
}

TEST(Repeatability, DividesByTheSmallerCount) {
  const cv::Size image(300, 300);
  const std::vector<cv::KeyPoint> keypoints1 = {{50, 50, 8}, {150, 50, 8}, {250, 50, 8}, {50, 150, 8}};
  const std::vector<cv::KeyPoint> keypoints2 = {{50, 50, 8}, {150, 50, 8}, {200, 200, 8}};
  const RepeatabilityResult result = repeatability(keypoints1, keypoints2, cv::Matx33d::eye(), image, image);
  EXPECT_EQ(result.n1, 4);
  EXPECT_EQ(result.n2, 3);
  EXPECT_EQ(result.correspondences, 2);
  EXPECT_DOUBLE_EQ(result.repeatability, 2.0 / 3.0);
}

TEST(Repeatability, IsOneToOneAndGreedyBySmallestError) {
  const cv::Size image(300, 300);
  // Normalised, the pairs are discs of radius 30 whose centres are as far apart as the keypoints: A (100)
  // corresponds to X (101.5) and Y (92), B (104.5) only to X. Greedy takes A-X, the smallest error, which
  // leaves B without a partner: 1 correspondence, though the bipartite maximum would be 2 (A-Y, B-X).
  ASSERT_LT(equal_discs_error(30, 1.5), equal_discs_error(30, 3.0));
  ASSERT_LT(equal_discs_error(30, 8.0), 0.4);
  ASSERT_GT(equal_discs_error(30, 12.5), 0.4);
  const std::vector<cv::KeyPoint> keypoints1 = {{100, 100, 10}, {104.5, 100, 10}};
  const std::vector<cv::KeyPoint> keypoints2 = {{101.5, 100, 10}, {92, 100, 10}};
  const RepeatabilityResult result = repeatability(keypoints1, keypoints2, cv::Matx33d::eye(), image, image);
  EXPECT_EQ(result.correspondences, 1);
  // Two detections at the same place in image 2 count once.
  const RepeatabilityResult twice =
      repeatability({{100, 100, 10}}, {{100, 100, 10}, {100, 100, 10}}, cv::Matx33d::eye(), image, image);
  EXPECT_EQ(twice.n2, 2);
  EXPECT_EQ(twice.correspondences, 1);
  EXPECT_DOUBLE_EQ(twice.repeatability, 1.0);
}

TEST(Repeatability, ToleratedOffsetIsInPixelsAfterNormalisation) {
  // Both regions are scaled so that the image-1 region has radius 30, their centres are not: an offset of
  // 5 px between 4 px keypoints is an offset of 5/30 of the normalised radius (error ~0.2), while 16 px
  // between 100 px keypoints is 16/30 of it (error ~0.5).
  const cv::Size image(400, 400);
  const cv::Matx33d identity = cv::Matx33d::eye();
  EXPECT_EQ(repeatability({{100, 100, 4}}, {{105, 100, 4}}, identity, image, image).correspondences, 1);
  EXPECT_EQ(repeatability({{200, 200, 100}}, {{216, 200, 100}}, identity, image, image).correspondences, 0);
  // The radius is an option: with 60 the larger pair corresponds.
  RepeatabilityOptions wider;
  wider.normalised_radius = 60;
  EXPECT_EQ(repeatability({{200, 200, 100}}, {{216, 200, 100}}, identity, image, image, wider).correspondences, 1);
}

TEST(Repeatability, ScaleChangeBreaksCorrespondence) {
  const cv::Size image(300, 300);
  // Same centre, diameter doubled: overlap error 0.75.
  EXPECT_EQ(repeatability({{150, 150, 10}}, {{150, 150, 20}}, cv::Matx33d::eye(), image, image).correspondences, 0);
  // Diameter 1.2 times: error 1 - 1/1.44 ≈ 0.31, still a correspondence.
  EXPECT_EQ(repeatability({{150, 150, 10}}, {{150, 150, 12}}, cv::Matx33d::eye(), image, image).correspondences, 1);
}

TEST(Repeatability, EmptyCommonPartGivesZero) {
  const cv::Size image(100, 100);
  const RepeatabilityResult result = repeatability({}, {{50, 50, 5}}, cv::Matx33d::eye(), image, image);
  EXPECT_EQ(result.n1, 0);
  EXPECT_EQ(result.n2, 1);
  EXPECT_EQ(result.repeatability, 0.0);
}

TEST(Repeatability, RejectsBadInput) {
  const cv::Size image(100, 100);
  const cv::Matx33d identity = cv::Matx33d::eye();
  EXPECT_THROW(repeatability({{50, 50, 0}}, {}, identity, image, image), std::invalid_argument);
  EXPECT_THROW(repeatability({}, {{NAN, 50, 5}}, identity, image, image), std::invalid_argument);
  EXPECT_THROW(repeatability({}, {}, cv::Matx33d(1, 2, 3, 2, 4, 6, 0, 0, 1), image, image), std::invalid_argument);
  EXPECT_THROW(repeatability({}, {}, identity, cv::Size(0, 10), image), std::invalid_argument);
  RepeatabilityOptions too_lenient;
  too_lenient.max_overlap_error = 0.6;
  EXPECT_THROW(repeatability({}, {}, identity, image, image, too_lenient), std::invalid_argument);
}

TEST(Repeatability, PrefiltersLoseNoCorrespondence) {
  // Multi-scale keypoints with localisation noise and some scale noise, under a perspective homography with
  // a strong local anisotropy: the grid and the cheap bounds must find exactly what all pairs find.
  const cv::Size image(640, 480);
  const cv::Matx33d h(0.7, 0.25, 40, -0.15, 1.05, 10, 4e-4, -1e-4, 1);
  const std::vector<cv::KeyPoint> keypoints1 = random_keypoints(600, image, 3, 50, 5);
  std::vector<cv::KeyPoint> keypoints2 = transformed(keypoints1, h);
  std::mt19937 rng(6);
  std::normal_distribution<float> shift(0.0f, 4.0f);
  std::uniform_real_distribution<float> rescale(0.7f, 1.4f);
  for (cv::KeyPoint& kp : keypoints2) {
    kp.pt += cv::Point2f(shift(rng), shift(rng));
    kp.size *= rescale(rng);
  }
  const std::vector<cv::KeyPoint> extra = random_keypoints(600, image, 3, 50, 7);  // unrelated detections
  keypoints2.insert(keypoints2.end(), extra.begin(), extra.end());

  const RepeatabilityResult fast = repeatability(keypoints1, keypoints2, h, image, image);
  const RepeatabilityResult oracle = all_pairs_repeatability(keypoints1, keypoints2, h, image, image);
  EXPECT_EQ(fast.n1, oracle.n1);
  EXPECT_EQ(fast.n2, oracle.n2);
  EXPECT_EQ(fast.correspondences, oracle.correspondences);
  EXPECT_GT(fast.correspondences, 100);
  EXPECT_LT(fast.correspondences, std::min(fast.n1, fast.n2));
}

// Speed of this case is a benchmark matter; here only the result counts.
TEST(Repeatability, LargeSetsWithImperfectLocalisationStayRepeatable) {
  const cv::Size image(1000, 700);
  const cv::Matx33d h(0.9, 0.1, 20, -0.1, 0.9, 30, 1e-5, 2e-5, 1);
  const std::vector<cv::KeyPoint> keypoints1 = random_keypoints(5000, image, 3, 60, 4);
  std::vector<cv::KeyPoint> keypoints2 = transformed(keypoints1, h);
  for (cv::KeyPoint& kp : keypoints2) kp.pt += cv::Point2f(1.5f, -1.0f);  // imperfect localisation
  const RepeatabilityResult result = repeatability(keypoints1, keypoints2, h, image, image);
  EXPECT_GT(result.repeatability, 0.9);
}

class HomographyFile : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& text) {
    path_ = std::filesystem::temp_directory_path() /
            ("kazeslam_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_H");
    std::ofstream(path_) << text;
    return path_;
  }
  void TearDown() override {
    if (!path_.empty()) std::filesystem::remove(path_);
  }

  // The message of the runtime_error that reading `path` throws (fails the test when nothing is thrown).
  static std::string error_reading(const std::filesystem::path& path) {
    try {
      read_homography(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no exception reading " << path;
    return {};
  }

  std::filesystem::path path_;
};

TEST_F(HomographyFile, ReadsNineNumbers) {
  const cv::Matx33d h = read_homography(write("  1 0 2.5e+01\n0 +1 -3\n1e-4 0 1\n"));
  EXPECT_DOUBLE_EQ(h(0, 2), 25.0);
  EXPECT_DOUBLE_EQ(h(1, 2), -3.0);
  EXPECT_DOUBLE_EQ(h(2, 0), 1e-4);
}

TEST_F(HomographyFile, ReadsTheOxfordFile) {
  const std::filesystem::path path = test::shared_dir() / "data/oxford/graf/H1to2p";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "skipped: test data not found at " << path.string();
  const cv::Matx33d h = read_homography(path);
  EXPECT_NEAR(h(0, 0), 0.87976964, 1e-12);
  EXPECT_NEAR(h(1, 2), 153.15784, 1e-9);
  EXPECT_DOUBLE_EQ(h(2, 2), 1.0);
}

TEST_F(HomographyFile, ErrorsNameTheFileAndTheProblem) {
  const std::filesystem::path missing = std::filesystem::temp_directory_path() / "kazeslam_no_such_H";
  EXPECT_NE(error_reading(missing).find(missing.string() + ": not found"), std::string::npos);
  EXPECT_NE(error_reading(std::filesystem::temp_directory_path()).find("is a directory"), std::string::npos);

  const std::filesystem::path path = write("1 0 0\n0 1 0\n0 0\n");
  EXPECT_NE(error_reading(path).find(path.string()), std::string::npos);
  EXPECT_NE(error_reading(path).find("expected 9 numbers (a 3x3 matrix), found 8"), std::string::npos);
  EXPECT_NE(error_reading(write("")).find("found 0"), std::string::npos);
  EXPECT_NE(error_reading(write("1 0 0 0 1 0 0 0 1 1")).find("found 10"), std::string::npos);
  EXPECT_NE(error_reading(write("1 0 0\n0 one 0\n0 0 1\n")).find("entry 5 'one' is not a valid number"),
            std::string::npos);
  EXPECT_NE(error_reading(write("1 0 0\n0 1 0\n0 0 1,\n")).find("entry 9 '1,' is not a valid number"),
            std::string::npos);
  EXPECT_NE(error_reading(write("1 0 0\n0 nan 0\n0 0 1\n")).find("entry 5 'nan' is not finite"), std::string::npos);
  EXPECT_NE(error_reading(write("1 2 3\n2 4 6\n0 0 1\n")).find("singular"), std::string::npos);
}

// Published repeatabilities for graf 1->2 (overlap error 40%, IJCV 2005 Fig. 13) are about 0.5-0.7 for
// Hessian-type detectors. OpenCV's AKAZE is one; the band is loose (0.3-0.9) because AKAZE's circles are
// not affine-adapted, so a 20-degree viewpoint change costs it more than the affine detectors of the paper,
// while a value near 1 would mean the protocol accepts nearly any nearby pair.
TEST(RepeatabilityOnOxford, OpenCvAkazeOnGrafOneToTwoIsPlausible) {
  const std::filesystem::path sequence = test::shared_dir() / "data/oxford/graf";
  const cv::Mat image1 = test::load_grey(sequence / "img1.png");
  KAZESLAM_SKIP_IF_MISSING(image1, sequence / "img1.png");
  const cv::Mat image2 = test::load_grey(sequence / "img2.png");
  KAZESLAM_SKIP_IF_MISSING(image2, sequence / "img2.png");
  const cv::Matx33d h = read_homography(sequence / "H1to2p");

  const cv::Ptr<cv::AKAZE> akaze = cv::AKAZE::create();
  std::vector<cv::KeyPoint> keypoints1, keypoints2;
  akaze->detect(image1, keypoints1);
  akaze->detect(image2, keypoints2);
  const RepeatabilityResult result = repeatability(keypoints1, keypoints2, h, image1.size(), image2.size());
  std::cout << "graf 1->2, cv::AKAZE: " << keypoints1.size() << " / " << keypoints2.size() << " keypoints, "
            << result.n1 << " / " << result.n2 << " in the common part, " << result.correspondences
            << " correspondences, repeatability " << result.repeatability << "\n";
  EXPECT_GT(result.n1, 500);
  EXPECT_GT(result.repeatability, 0.3);
  EXPECT_LT(result.repeatability, 0.9);
}

}  // namespace
}  // namespace kazeslam::eval
