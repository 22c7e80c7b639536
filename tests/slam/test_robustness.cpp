// Bad input never breaks the tracker: blank, empty, wrong-size and wrong-type images, repeated, missing and
// jumping stamps, frames where nothing is found, no detections at all. Each is reported in the frame's
// issues (degraded or lost), the pose stays finite, and tracking resumes when good frames return.
#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "kazeslam/slam/tracker.hpp"
#include "synthetic_world.hpp"

namespace kazeslam::slam {
namespace {

class TrackerRobustness : public ::testing::Test {
 protected:
  io::Calibration calibration = test::freiburg1_calibration();
  PinholeCamera camera{calibration};
  std::vector<Eigen::Vector3d> points;
  test::KnownCorrespondences* correspondences = nullptr;
  std::unique_ptr<Tracker> tracker;
  cv::Mat image = test::textured_image(calibration.width, calibration.height);
  std::mt19937_64 random{6};
  std::size_t frame = 0;

  void SetUp() override {
    std::mt19937_64 world(1);
    points = test::random_points(400, Eigen::Vector3d(-3, -2, 2), Eigen::Vector3d(3, 2, 6), world);
    auto matcher = std::make_unique<test::KnownCorrespondences>();
    correspondences = matcher.get();
    tracker = std::make_unique<Tracker>(calibration, TrackerOptions{}, std::move(matcher));
  }

  // The next frame of the wobbling trajectory; `stamp` defaults to its true time, `visible` = false hides
  // every point from the matcher and the detections.
  FrameResult step(const cv::Mat& frame_image, std::optional<double> stamp = std::nullopt, bool visible = true) {
    const double t = static_cast<double>(frame++) / 30.0;
    test::SyntheticFrame data = test::observe(points, test::wobbling_pose(t), camera, 0.5, random);
    if (!visible) data = {};
    correspondences->set_frame(data);
    const FrameResult result = tracker->process(frame_image, stamp.value_or(t), data.detections);
    EXPECT_TRUE(result.position.allFinite() && result.orientation.coeffs().allFinite()) << "frame " << frame - 1;
    EXPECT_TRUE(tracker->state().mean().allFinite() && tracker->state().covariance().allFinite());
    return result;
  }

  FrameResult step() { return step(image); }

  static bool tracking(const FrameResult& r) { return !r.stats.lost && !r.stats.degraded && r.stats.inliers() >= 10; }
};

TEST_F(TrackerRobustness, BadImagesAreReportedAndSkipped) {
  for (int i = 0; i < 40; ++i) step();
  ASSERT_TRUE(tracking(step()));

  const FrameResult black = step(cv::Mat::zeros(image.size(), CV_8U));
  EXPECT_TRUE(black.stats.issues.blank_image);
  EXPECT_TRUE(black.stats.degraded);
  EXPECT_FALSE(black.stats.lost);
  EXPECT_EQ(black.stats.matched, 0u);

  cv::Mat small;
  cv::resize(image, small, cv::Size(320, 240));
  EXPECT_TRUE(step(small).stats.issues.bad_image);
  EXPECT_TRUE(step(cv::Mat()).stats.issues.bad_image);
  cv::Mat floating;
  image.convertTo(floating, CV_32F);
  EXPECT_TRUE(step(floating).stats.issues.bad_image);
  cv::Mat colour;
  cv::cvtColor(image, colour, cv::COLOR_GRAY2BGR);
  const FrameResult bgr = step(colour);  // colour is fine: converted
  EXPECT_FALSE(bgr.stats.issues.any()) << bgr.stats.issues.to_string() << " inliers " << bgr.stats.inliers() << " matched " << bgr.stats.matched << " searched " << bgr.stats.searched << " predicted " << bgr.stats.predicted;
  EXPECT_TRUE(tracking(step()));
}

TEST_F(TrackerRobustness, StampProblemsAreReportedAndTheFilterGoesOn) {
  for (int i = 0; i < 40; ++i) step();
  const double last_stamp = static_cast<double>(frame - 1) / 30.0;
  const FrameResult repeated = step(image, last_stamp);
  EXPECT_TRUE(repeated.stats.issues.time_jump);
  EXPECT_EQ(repeated.stats.dt_ticks, 1.0);
  const FrameResult not_a_number = step(image, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(not_a_number.stats.issues.time_jump);
  // A 5 s gap in the stamps (the camera moved one frame's worth): the motion is forgotten, tracking goes on.
  const FrameResult gap = step(image, static_cast<double>(frame) / 30.0 + 5.0);
  EXPECT_TRUE(gap.stats.issues.time_jump);
  EXPECT_FALSE(gap.stats.lost);
  for (int i = 0; i < 5; ++i) step(image, static_cast<double>(frame) / 30.0 + 5.0);
  EXPECT_TRUE(tracking(step(image, static_cast<double>(frame) / 30.0 + 5.0)));
  // A dropped frame is two ticks, not a problem.
  ++frame;
  const FrameResult dropped = step(image, static_cast<double>(frame) / 30.0 + 5.0);
  EXPECT_NEAR(dropped.stats.dt_ticks, 2.0, 1e-9);
  EXPECT_FALSE(dropped.stats.issues.time_jump);
}

TEST_F(TrackerRobustness, LosingEverythingReinitialisesAndTrackingResumes) {
  for (int i = 0; i < 40; ++i) step();
  const TrackerOptions& options = tracker->options();
  std::size_t lost_at = 0;
  for (int i = 1; i <= options.max_untracked_frames + 5; ++i) {
    const FrameResult nothing = step(image, std::nullopt, false);
    EXPECT_TRUE(nothing.stats.issues.few_inliers || nothing.stats.issues.no_features);
    if (nothing.stats.issues.reinitialised) lost_at = static_cast<std::size_t>(i);
    EXPECT_EQ(nothing.stats.lost, i > options.max_untracked_frames) << i;
  }
  EXPECT_EQ(lost_at, static_cast<std::size_t>(options.max_untracked_frames + 1));
  EXPECT_EQ(tracker->state().feature_count(), 0u);
  // Good frames again: new features from the next frame on, tracked from the one after.
  step();
  step();
  std::size_t tracked = 0;
  for (int i = 0; i < 20; ++i) tracked += tracking(step());
  EXPECT_EQ(tracked, 20u);
}

TEST_F(TrackerRobustness, NoDetectionsEverIsLostButFinite) {
  for (int i = 0; i < 30; ++i) {
    const FrameResult r = step(image, std::nullopt, false);
    EXPECT_EQ(r.stats.features, 0u);
    EXPECT_TRUE(r.stats.issues.no_features);
    EXPECT_EQ(r.stats.lost, i >= tracker->options().max_untracked_frames);
  }
}

TEST(TrackerOptions, InvalidOptionsThrowNamingThem) {
  const io::Calibration calibration = test::freiburg1_calibration();
  TrackerOptions options;
  options.tick_seconds = 0.0;
  EXPECT_THROW(Tracker(calibration, options), std::invalid_argument);
  options = {};
  options.ransac.confidence = 1.0;
  EXPECT_THROW(Tracker(calibration, options), std::invalid_argument);
  options = {};
  options.map.grid_columns = 0;
  EXPECT_THROW(Tracker(calibration, options), std::invalid_argument);
  options = {};
  options.map.initialisation_surplus = -1;
  EXPECT_THROW(Tracker(calibration, options), std::invalid_argument);
  options = {};
  options.process_noise.linear_acceleration_std = -1.0;
  EXPECT_THROW(Tracker(calibration, options), std::invalid_argument);
}

}  // namespace
}  // namespace kazeslam::slam
