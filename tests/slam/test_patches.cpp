// Active search on rendered views of a textured plane: the warped template of a feature is found at the
// feature's true projection within half a pixel after a known camera motion; warping is what makes a
// rolled view match; the search stays inside the gate; its correlation is OpenCV's.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/eval/ate.hpp"
#include "kazeslam/slam/detector.hpp"
#include "kazeslam/slam/patches.hpp"
#include "kazeslam/slam/tracker.hpp"
#include "support/instruction_sets.hpp"
#include "synthetic_world.hpp"

namespace kazeslam::slam {
namespace {

constexpr double kPlaneZ = 3.0;
constexpr double kTexelsPerMetre = 200.0;

// Smooth random texture: uniform noise blurred over a few texels, stretched to 0..255.
cv::Mat1f plane_texture() {
  cv::Mat1f texture(1200, 1200);
  cv::RNG rng(3);
  rng.fill(texture, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.5);
  cv::normalize(texture, texture, 0.0, 255.0, cv::NORM_MINMAX);
  return texture;
}

Eigen::Vector2d texture_coordinates(const Eigen::Vector3d& point, const cv::Mat1f& texture) {
  return {point.x() * kTexelsPerMetre + texture.cols / 2.0, point.y() * kTexelsPerMetre + texture.rows / 2.0};
}

// The plane z = kPlaneZ seen from `pose` through the distorting camera, by casting one ray per pixel.
cv::Mat render(const PinholeCamera& camera, const CameraPose& pose, const cv::Mat1f& texture) {
  cv::Mat1f map_x(camera.height(), camera.width()), map_y(camera.height(), camera.width());
  for (int v = 0; v < camera.height(); ++v) {
    for (int u = 0; u < camera.width(); ++u) {
      const Eigen::Vector3d ray = pose.rotation * *camera.back_project(Eigen::Vector2d(u, v));
      const Eigen::Vector3d hit = pose.position + ray * ((kPlaneZ - pose.position.z()) / ray.z());
      const Eigen::Vector2d t = texture_coordinates(hit, texture);
      map_x(v, u) = static_cast<float>(t.x());
      map_y(v, u) = static_cast<float>(t.y());
    }
  }
  cv::Mat1f image;
  cv::remap(texture, image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  cv::Mat grey;
  image.convertTo(grey, CV_8U);
  return grey;
}

// The plane point seen at `pixel` from `pose`.
Eigen::Vector3d plane_point(const PinholeCamera& camera, const CameraPose& pose, const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d ray = pose.rotation * *camera.back_project(pixel);
  return pose.position + ray * ((kPlaneZ - pose.position.z()) / ray.z());
}

class PatchSearch : public ::testing::Test {
 protected:
  PinholeCamera camera{test::freiburg1_calibration()};
  cv::Mat1f texture = plane_texture();
  CameraPose first;  // at the origin, looking along +z at the plane
  cv::Mat first_image = render(camera, first, texture);

  // Stores the patch of `pixel` in the first view, predicts it for `second` and searches the second view
  // around a prediction `prediction_error` away from the true projection with S = diag(9, 9).
  struct Outcome {
    Eigen::Vector2d truth;
    std::optional<CorrelationPeak> peak;
  };
  Outcome find_in(const CameraPose& second, const cv::Mat& second_image, const Eigen::Vector2d& pixel, bool warp,
                  const Eigen::Vector2d& prediction_error, double s_diagonal = 9.0) const {
    const Eigen::Vector3d point = plane_point(camera, first, pixel);
    const Eigen::Vector2d truth = *camera.project(second.rotation.transpose() * (point - second.position));
    const Eigen::Vector3d ray = (point - first.position).normalized();
    const StoredPatch patch = store_patch(first_image, pixel, first, ray, 41);
    const Eigen::Vector2d predicted = truth + prediction_error;
    std::optional<cv::Mat1f> templ;
    if (warp) {
      templ = predict_template(patch, Eigen::Vector4d(point.x(), point.y(), point.z(), 1.0), second, predicted, camera, 13);
    } else {
      templ = cv::Mat1f(patch.pixels(cv::Rect(14, 14, 13, 13)).clone());
    }
    if (!templ) return {truth, std::nullopt};
    return {truth, search_template(second_image, *templ, predicted, Eigen::Matrix2d::Identity() * s_diagonal,
                                   kChiSquare95TwoDof, 0.8)};
  }
};

// The search's own ZNCC against OpenCV's TM_CCOEFF_NORMED, for regions narrower and wider than every
// vector width (1 to 64 positions a row) and a window that is flat, on every compiled instruction set.
void expect_zncc_matches_opencv() {
  cv::RNG rng(5);
  for (const int cols : {1, 3, 4, 5, 8, 9, 16, 17, 33, 64}) {
    cv::Mat1f region(9 + 12, cols + 12), templ(13, 13);
    rng.fill(region, cv::RNG::UNIFORM, 0.0, 255.0);
    rng.fill(templ, cv::RNG::UNIFORM, 0.0, 255.0);
    cv::Mat1f expected;
    cv::matchTemplate(region, templ, expected, cv::TM_CCOEFF_NORMED);
    const cv::Mat1f scores = zncc_scores(region, templ);
    ASSERT_EQ(scores.size(), expected.size());
    EXPECT_LT(cv::norm(scores, expected, cv::NORM_INF), 1e-5) << cols << " positions a row";
  }
  cv::Mat1f flat(13, 14, 80.0f), templ(13, 13);
  rng.fill(templ, cv::RNG::UNIFORM, 0.0, 255.0);
  const cv::Mat1f scores = zncc_scores(flat, templ);
  EXPECT_EQ(scores(0, 0), 0.0f);
  EXPECT_EQ(scores(0, 1), 0.0f);
}

TEST(ZnccScores, MatchOpenCvsNormalisedCorrelationOnEveryInstructionSet) {
  test::on_every_instruction_set([](const char*) { expect_zncc_matches_opencv(); });
}

TEST_F(PatchSearch, WarpedPatchIsFoundAtTheProjectionAfterAKnownMotion) {
  const CameraPose second = test::pose_from(Eigen::Vector3d(0.25, -0.1, 0.2), 0.12, -0.08);
  const cv::Mat second_image = render(camera, second, texture);
  double worst = 0.0;
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(320, 240), Eigen::Vector2d(200.4, 150.7), Eigen::Vector2d(450, 330),
                                      Eigen::Vector2d(380.2, 120.9)}) {
    const Outcome outcome = find_in(second, second_image, pixel, true, Eigen::Vector2d(1.3, -0.8));
    ASSERT_TRUE(outcome.peak) << "feature at " << pixel.transpose();
    EXPECT_GT(outcome.peak->correlation, 0.9);
    const double error = (outcome.peak->pixel - outcome.truth).norm();
    EXPECT_LT(error, 0.5) << "feature at " << pixel.transpose();
    worst = std::max(worst, error);
  }
  std::cout << "largest distance of a found patch from the true projection: " << worst << " px\n";
}

// template_warp's nine exact samples and biquadratic in between, against every template pixel's own ray
// intersected with the feature's plane and projected into the initial view, for features at the centre
// and in the corners (where the fr1 lens distorts most) and views moved, tilted and rolled.
TEST_F(PatchSearch, TemplateWarpFollowsTheRayPlaneIntersectionWithinAFewThousandthsOfAPixel) {
  CameraPose rolled = test::pose_from(Eigen::Vector3d(-0.3, 0.2, 0.4), -0.2, 0.15);
  rolled.rotation = rolled.rotation * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double worst = 0.0;
  for (const CameraPose& second : {test::pose_from(Eigen::Vector3d(0.25, -0.1, 0.2), 0.12, -0.08), rolled}) {
    for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(320, 240), Eigen::Vector2d(40.5, 35.2), Eigen::Vector2d(600.3, 450.8),
                                        Eigen::Vector2d(610.0, 30.0)}) {
      const Eigen::Vector3d point = plane_point(camera, first, pixel);
      const Eigen::Vector3d normal = (point - first.position).normalized();
      const StoredPatch patch = store_patch(first_image, pixel, first, normal, 41);
      const std::optional<Eigen::Vector2d> seen = camera.project(second.rotation.transpose() * (point - second.position));
      if (!seen || !camera.in_image(*seen, 8.0)) continue;
      const Eigen::Vector2d predicted = *seen + Eigen::Vector2d(0.7, -0.4);
      const std::optional<TemplateWarp> warp =
          template_warp(patch, Eigen::Vector4d(point.x(), point.y(), point.z(), 1.0), second, predicted, camera, 13);
      ASSERT_TRUE(warp) << pixel.transpose();
      // A pixel of the second view -> the first view's pixel of the same point of the plane.
      const auto through_plane = [&](const Eigen::Vector2d& q) {
        const Eigen::Vector3d ray = second.rotation * *camera.back_project(q);
        const Eigen::Vector3d hit = second.position + ray * (normal.dot(point - second.position) / normal.dot(ray));
        return *camera.project(first.rotation.transpose() * (hit - first.position));
      };
      const Eigen::Vector2d centre = through_plane(predicted);
      for (int y = 0; y < 13; ++y) {
        for (int x = 0; x < 13; ++x) {
          const Eigen::Vector2d expected = through_plane(predicted + Eigen::Vector2d(x - 6, y - 6)) - centre +
                                           Eigen::Vector2d::Constant(20.0);
          worst = std::max(worst, (Eigen::Vector2d(warp->x(y, x), warp->y(y, x)) - expected).norm());
        }
      }
    }
  }
  std::cout << "largest distance of the interpolated warp from the exact one: " << worst << " px\n";
  // 0.0018 px measured: a sixth of this bound, which is a sixth of cv::remap's 1/32 px grid.
  EXPECT_LT(worst, 0.005);
}

TEST_F(PatchSearch, WarpingIsWhatMatchesARolledView) {
  // 25 degrees about the optical axis: the unwarped patch no longer correlates, the warped one does.
  CameraPose rolled;
  rolled.rotation = Eigen::AngleAxisd(0.44, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const cv::Mat rolled_image = render(camera, rolled, texture);
  const Eigen::Vector2d pixel(300, 260);
  const Outcome warped = find_in(rolled, rolled_image, pixel, true, Eigen::Vector2d::Zero());
  ASSERT_TRUE(warped.peak);
  EXPECT_LT((warped.peak->pixel - warped.truth).norm(), 0.5);
  const Outcome unwarped = find_in(rolled, rolled_image, pixel, false, Eigen::Vector2d::Zero());
  EXPECT_TRUE(!unwarped.peak || (unwarped.peak->pixel - unwarped.truth).norm() > 0.5 || unwarped.peak->correlation < 0.9);
}

TEST_F(PatchSearch, SearchStaysInsideTheGate) {
  const CameraPose second = test::pose_from(Eigen::Vector3d(0.1, 0.0, 0.0), 0.05, 0.0);
  const cv::Mat second_image = render(camera, second, texture);
  // The true position is 12 px from the prediction; the 95% gate of S = I reaches 2.45 px.
  const Outcome outside = find_in(second, second_image, Eigen::Vector2d(320, 240), true, Eigen::Vector2d(12, 0), 1.0);
  EXPECT_FALSE(outside.peak);
  const Outcome inside = find_in(second, second_image, Eigen::Vector2d(320, 240), true, Eigen::Vector2d(1.5, 0), 1.0);
  ASSERT_TRUE(inside.peak);
  EXPECT_LT((inside.peak->pixel - inside.truth).norm(), 0.5);
}

TEST_F(PatchSearch, MatcherNeedsTextureAndAKnownFeature) {
  PatchMatcher matcher(camera);
  SearchRequest request;
  request.id = 1;
  request.predicted_pixel = {320, 240};
  request.innovation_covariance = Eigen::Matrix2d::Identity() * 4.0;
  request.gate_chi2 = kChiSquare95TwoDof;
  request.point_world = Eigen::Vector4d(0, 0, 3, 1);
  EXPECT_FALSE(matcher.find(request, first, first_image));  // never added
  const cv::Mat flat(first_image.size(), CV_8U, cv::Scalar(128));
  cv::KeyPoint keypoint(cv::Point2f(320, 240), 7.0f);
  matcher.add_feature(1, keypoint, Eigen::Vector3d::UnitZ(), first, flat);
  EXPECT_FALSE(matcher.find(request, first, flat));  // a flat template correlates with anything: refused
  matcher.add_feature(1, keypoint, Eigen::Vector3d::UnitZ(), first, first_image);
  const std::optional<Eigen::Vector2d> found = matcher.find(request, first, first_image);
  ASSERT_TRUE(found);
  EXPECT_LT((*found - Eigen::Vector2d(320, 240)).norm(), 0.1);
  EXPECT_THROW(PatchMatcher(camera, PatchOptions{41, 14, 0.8, 2.0}), std::invalid_argument);
}

TEST_F(PatchSearch, TrackerFollowsRenderedViewsWithPatchesAndFast) {
  // The whole loop with the default matcher: FAST detections, stored patches, warped templates, ZNCC.
  Tracker tracker(test::freiburg1_calibration());
  const std::unique_ptr<Detector> detector = make_detector("fast");
  std::vector<Eigen::Vector3d> estimate, truth;
  std::size_t tracked = 0;
  constexpr int kFrames = 45;
  for (int frame = 0; frame < kFrames; ++frame) {
    const double t = frame / 30.0;
    const CameraPose pose = test::wobbling_pose(t);
    const cv::Mat view = render(camera, pose, texture);
    const FrameResult result = tracker.process(view, t, detector->detect(view));
    tracked += !result.stats.degraded && !result.stats.lost && result.stats.inliers() >= 10;
    estimate.push_back(result.position);
    truth.push_back(pose.position);
  }
  EXPECT_GE(tracked, static_cast<std::size_t>(kFrames - 2));  // all but the first (no features yet)
  const eval::AteResult ate = eval::absolute_trajectory_error(estimate, truth, eval::Alignment::sim3);
  double path = 0.0;
  for (std::size_t i = 1; i < truth.size(); ++i) path += (truth[i] - truth[i - 1]).norm();
  std::cout << "rendered plane, patches: ATE Sim(3) " << ate.statistics.rmse << " m over a " << path << " m path\n";
  // 5% of the path: these are the first 1.5 s of a monocular filter, while the first depths still converge.
  EXPECT_LT(ate.statistics.rmse, 0.05 * path);
}

}  // namespace
}  // namespace kazeslam::slam
