// The tracking overlay against hand-computed geometry (ellipse semi-axes along the eigenvectors of S, marks
// at the measured pixels, cv::resize's pixel-centre mapping when scaled), its robustness to non-finite and
// outside points, and the sink's files, video and errors.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "kazeslam/viz/overlay.hpp"
#include "support/exception_message.hpp"
#include "support/scoped_environment.hpp"

namespace kazeslam::viz {
namespace {

namespace fs = std::filesystem;
using slam::FeatureObservation;
using slam::MatchOutcome;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

const std::vector<MatchOutcome> kAllOutcomes{MatchOutcome::NotSearched, MatchOutcome::NotFound,
                                             MatchOutcome::OutsideGate, MatchOutcome::LowInnovationInlier,
                                             MatchOutcome::Rescued,     MatchOutcome::Rejected};

OverlayOptions without_legend() {
  OverlayOptions options;
  options.draw_legend = false;
  return options;
}

FeatureObservation observation(Eigen::Vector2d predicted, MatchOutcome outcome,
                               std::optional<Eigen::Vector2d> measured = std::nullopt,
                               Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity()) {
  FeatureObservation out;
  out.predicted = predicted;
  out.innovation_covariance = covariance;
  out.measured = measured;
  out.outcome = outcome;
  return out;
}

cv::Vec3b bgr(const cv::Scalar& colour) {
  return {static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]), static_cast<uchar>(colour[2])};
}

// Whether some pixel within `radius` of `at` (rounded) has exactly `colour`.
bool has_colour_near(const cv::Mat& overlay, const Eigen::Vector2d& at, const cv::Scalar& colour, int radius = 1) {
  const int cx = static_cast<int>(std::lround(at.x()));
  const int cy = static_cast<int>(std::lround(at.y()));
  for (int y = cy - radius; y <= cy + radius; ++y) {
    for (int x = cx - radius; x <= cx + radius; ++x) {
      if (x >= 0 && y >= 0 && x < overlay.cols && y < overlay.rows && overlay.at<cv::Vec3b>(y, x) == bgr(colour)) {
        return true;
      }
    }
  }
  return false;
}

bool is_black_around(const cv::Mat& overlay, const Eigen::Vector2d& at, int radius = 1) {
  const cv::Rect window(static_cast<int>(std::lround(at.x())) - radius, static_cast<int>(std::lround(at.y())) - radius,
                        2 * radius + 1, 2 * radius + 1);
  return cv::countNonZero(overlay(window).reshape(1)) == 0;
}

// The largest distance from `centre` of a drawn (non-black) pixel; -1 when nothing is drawn.
double farthest_drawn_pixel(const cv::Mat& overlay, const Eigen::Vector2d& centre) {
  double farthest = -1.0;
  for (int y = 0; y < overlay.rows; ++y) {
    for (int x = 0; x < overlay.cols; ++x) {
      if (overlay.at<cv::Vec3b>(y, x) != cv::Vec3b(0, 0, 0)) {
        farthest = std::max(farthest, (Eigen::Vector2d(x, y) - centre).norm());
      }
    }
  }
  return farthest;
}

TEST(TrackingOverlay, GreyInputComesOutBgrOfTheSameSizeAndTheInputIsUntouched) {
  const cv::Mat grey(60, 80, CV_8UC1, cv::Scalar(100));
  const std::vector<cv::KeyPoint> detections{cv::KeyPoint(40.0f, 30.0f, 7.0f)};
  const std::vector<FeatureObservation> observations{
      observation({20.0, 20.0}, MatchOutcome::LowInnovationInlier, Eigen::Vector2d(22.0, 21.0))};
  const cv::Mat overlay = draw_tracking_overlay(grey, detections, observations, {});
  EXPECT_EQ(overlay.type(), CV_8UC3);
  EXPECT_EQ(overlay.size(), grey.size());
  EXPECT_EQ(cv::countNonZero(grey != 100), 0) << "the caller's image is not drawn on";

  const cv::Mat blank = draw_tracking_overlay(grey, {}, {}, {}, without_legend());
  EXPECT_EQ(cv::countNonZero(blank.reshape(1) != 100), 0) << "nothing to draw leaves the image as it was";

  const cv::Mat colour(60, 80, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat colour_overlay = draw_tracking_overlay(colour, detections, observations, {});
  EXPECT_EQ(colour_overlay.size(), colour.size());
  cv::Mat change;
  cv::absdiff(colour, cv::Scalar(10, 20, 30), change);
  EXPECT_EQ(cv::countNonZero(change.reshape(1)), 0) << "the caller's image is not drawn on";
  cv::absdiff(colour_overlay, cv::Scalar(10, 20, 30), change);
  EXPECT_GT(cv::countNonZero(change.reshape(1)), 0) << "the overlay is";
}

TEST(TrackingOverlay, SearchEllipsePassesThroughTheSemiAxesAlongTheEigenvectorsInTheOutcomesColour) {
  // S with eigenvalues 60 and 15 px^2, major axis at 30 degrees: semi-axes sqrt(5.9915 * lambda).
  const double angle = std::numbers::pi / 6.0;
  const Eigen::Vector2d major(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d minor(-std::sin(angle), std::cos(angle));
  const Eigen::Matrix2d covariance = 60.0 * major * major.transpose() + 15.0 * minor * minor.transpose();
  const double semi_major = std::sqrt(5.9915 * 60.0);  // 18.96 px
  const double semi_minor = std::sqrt(5.9915 * 15.0);  // 9.48 px
  const Eigen::Vector2d centre(100.0, 90.0);
  const cv::Mat black(180, 200, CV_8UC3, cv::Scalar::all(0));

  for (const MatchOutcome outcome : kAllOutcomes) {
    SCOPED_TRACE("outcome " + std::to_string(static_cast<int>(outcome)));
    const FeatureObservation feature = observation(centre, outcome, std::nullopt, covariance);
    const cv::Mat overlay = draw_tracking_overlay(black, {}, {&feature, 1}, {}, without_legend());
    const cv::Scalar colour = outcome_colour(outcome);
    for (const double side : {1.0, -1.0}) {
      EXPECT_TRUE(has_colour_near(overlay, centre + side * semi_major * major, colour));
      EXPECT_TRUE(has_colour_near(overlay, centre + side * semi_minor * minor, colour));
      EXPECT_TRUE(is_black_around(overlay, centre + side * 0.75 * semi_major * major));
      EXPECT_TRUE(is_black_around(overlay, centre + side * 1.25 * semi_major * major));
      EXPECT_TRUE(is_black_around(overlay, centre + side * 0.6 * semi_minor * minor));
      EXPECT_TRUE(is_black_around(overlay, centre + side * 1.4 * semi_minor * minor));
    }
    EXPECT_LE(farthest_drawn_pixel(overlay, centre), semi_major + 1.0);
  }
}

TEST(TrackingOverlay, OutcomesHaveDistinctColoursExceptTheTwoWaysOfNotFinding) {
  EXPECT_EQ(outcome_colour(MatchOutcome::NotFound), outcome_colour(MatchOutcome::OutsideGate));
  std::set<std::vector<double>> colours;
  for (const MatchOutcome outcome : kAllOutcomes) {
    const cv::Scalar colour = outcome_colour(outcome);
    colours.insert({colour[0], colour[1], colour[2]});
  }
  colours.insert({kDetectionColour[0], kDetectionColour[1], kDetectionColour[2]});
  EXPECT_EQ(colours.size(), kAllOutcomes.size());  // five outcome colours and the detections'
}

TEST(TrackingOverlay, RejectedMatchIsDrawnInTheRejectedColourAtTheMeasuredPixel) {
  const cv::Mat black(100, 120, CV_8UC3, cv::Scalar::all(0));
  const Eigen::Vector2d predicted(40.0, 50.0);
  const Eigen::Vector2d measured(80.0, 62.0);
  const FeatureObservation rejected = observation(predicted, MatchOutcome::Rejected, measured);
  OverlayOptions options = without_legend();
  options.draw_search_ellipses = false;
  const cv::Mat overlay = draw_tracking_overlay(black, {}, {&rejected, 1}, {}, options);
  const cv::Scalar pink = outcome_colour(MatchOutcome::Rejected);
  EXPECT_EQ(overlay.at<cv::Vec3b>(62, 80), bgr(pink));
  EXPECT_TRUE(has_colour_near(overlay, (predicted + measured) / 2.0, pink, 0)) << "the innovation joins them";
  EXPECT_TRUE(has_colour_near(overlay, predicted, pink, 0));
  EXPECT_LE(farthest_drawn_pixel(overlay, measured), (measured - predicted).norm() + 4.0);
}

TEST(TrackingOverlay, ScaledOverlayKeepsMarksOnTheirPixels) {
  // cv::resize maps pixel centres: overlay = (image + 0.5) * scale - 0.5, so at scale 3 image (10, 20) is
  // overlay (31, 61), where a ring of radius 2 is centred (it would be at (30, 60) for image * scale).
  const cv::Mat black(30, 40, CV_8UC1, cv::Scalar(0));
  const std::vector<cv::KeyPoint> detections{cv::KeyPoint(10.0f, 20.0f, 7.0f)};
  OverlayOptions options = without_legend();
  options.scale = 3.0;
  const cv::Mat overlay = draw_tracking_overlay(black, detections, {}, {}, options);
  EXPECT_EQ(overlay.size(), cv::Size(120, 90));
  for (const auto& [dx, dy] : {std::pair{2, 0}, std::pair{-2, 0}, std::pair{0, 2}, std::pair{0, -2}}) {
    EXPECT_EQ(overlay.at<cv::Vec3b>(61 + dy, 31 + dx), bgr(kDetectionColour)) << dx << ", " << dy;
  }
  EXPECT_EQ(overlay.at<cv::Vec3b>(61, 31), cv::Vec3b(0, 0, 0));
  options.scale = 0.5;
  EXPECT_EQ(draw_tracking_overlay(black, {}, {}, {}, options).size(), cv::Size(20, 15));
}

TEST(TrackingOverlay, DetectionsAreSmallRings) {
  const cv::Mat black(50, 60, CV_8UC3, cv::Scalar::all(0));
  const std::vector<cv::KeyPoint> detections{cv::KeyPoint(30.0f, 20.0f, 12.0f)};
  const cv::Mat overlay = draw_tracking_overlay(black, detections, {}, {}, without_legend());
  for (const auto& [dx, dy] : {std::pair{2, 0}, std::pair{-2, 0}, std::pair{0, 2}, std::pair{0, -2}}) {
    EXPECT_EQ(overlay.at<cv::Vec3b>(20 + dy, 30 + dx), bgr(kDetectionColour)) << dx << ", " << dy;
  }
  EXPECT_EQ(overlay.at<cv::Vec3b>(20, 30), cv::Vec3b(0, 0, 0));
  EXPECT_LE(farthest_drawn_pixel(overlay, {30.0, 20.0}), 2.5) << "small marks, whatever the keypoint's size";

  OverlayOptions options = without_legend();
  options.draw_detections = false;
  EXPECT_EQ(cv::countNonZero(draw_tracking_overlay(black, detections, {}, {}, options).reshape(1)), 0);
}

TEST(TrackingOverlay, NonFiniteAndOutsidePointsDrawNothing) {
  const cv::Mat black(60, 80, CV_8UC3, cv::Scalar::all(0));
  const std::vector<FeatureObservation> observations{
      observation({kNaN, 10.0}, MatchOutcome::LowInnovationInlier, Eigen::Vector2d(10.0, 10.0)),
      observation({kInfinity, 10.0}, MatchOutcome::Rescued),
      observation({-5.0, 30.0}, MatchOutcome::Rejected, Eigen::Vector2d(3.0, 30.0)),
      observation({80.0, 30.0}, MatchOutcome::NotFound),  // just past the last column's edge at 79.5
      observation({40.0, 1e300}, MatchOutcome::NotSearched),
  };
  const std::vector<cv::KeyPoint> detections{cv::KeyPoint(-3.0f, 5.0f, 7.0f), cv::KeyPoint(5.0f, 60.0f, 7.0f),
                                             cv::KeyPoint(std::nanf(""), 5.0f, 7.0f)};
  const cv::Mat overlay = draw_tracking_overlay(black, detections, observations, {}, without_legend());
  EXPECT_EQ(cv::countNonZero(overlay.reshape(1)), 0);
}

TEST(TrackingOverlay, BadCovarianceOrMeasurementLeavesOutOnlyThatPart) {
  const cv::Mat black(60, 80, CV_8UC3, cv::Scalar::all(0));
  const Eigen::Vector2d centre(40.0, 30.0);
  Eigen::Matrix2d not_finite = Eigen::Matrix2d::Identity();
  not_finite(0, 1) = kNaN;
  const Eigen::Matrix2d huge = 1e30 * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d indefinite = Eigen::Vector2d(50.0, -50.0).asDiagonal();
  for (const Eigen::Matrix2d& covariance : {not_finite, huge}) {
    const std::vector<FeatureObservation> observations{
        observation(centre, MatchOutcome::Rejected, Eigen::Vector2d(kNaN, 3.0), covariance),
        observation(centre, MatchOutcome::Rejected, Eigen::Vector2d(-40.0, 3.0), covariance)};
    const cv::Mat overlay = draw_tracking_overlay(black, {}, observations, {}, without_legend());
    EXPECT_TRUE(has_colour_near(overlay, centre, outcome_colour(MatchOutcome::Rejected), 0)) << "the prediction";
    EXPECT_LE(farthest_drawn_pixel(overlay, centre), 4.5) << "no ellipse, no measurement, no innovation";
  }
  // S with a negative eigenvalue (not a covariance) degenerates to a segment along the positive one.
  const FeatureObservation degenerate = observation(centre, MatchOutcome::NotFound, std::nullopt, indefinite);
  const cv::Mat overlay = draw_tracking_overlay(black, {}, {&degenerate, 1}, {}, without_legend());
  EXPECT_TRUE(has_colour_near(overlay, centre + Eigen::Vector2d(std::sqrt(5.9915 * 50.0), 0.0),
                              outcome_colour(MatchOutcome::NotFound)));
}

TEST(TrackingOverlay, WrongImageTypesAndOptionsAreNamed) {
  const auto error_for = [](const cv::Mat& image, const OverlayOptions& options = {}) {
    return test::message_of<std::invalid_argument>([&] { draw_tracking_overlay(image, {}, {}, {}, options); });
  };
  EXPECT_NE(error_for(cv::Mat(10, 10, CV_16UC1)).find("CV_16UC1"), std::string::npos);
  EXPECT_NE(error_for(cv::Mat(10, 10, CV_32FC3)).find("CV_32FC3"), std::string::npos);
  EXPECT_NE(error_for(cv::Mat(10, 10, CV_8UC4)).find("CV_8UC4"), std::string::npos);
  EXPECT_NE(error_for(cv::Mat()).find("empty"), std::string::npos);

  const cv::Mat image(10, 10, CV_8UC1, cv::Scalar(0));
  for (const double scale : {0.0, -1.0, kNaN, kInfinity}) {
    OverlayOptions options;
    options.scale = scale;
    EXPECT_NE(error_for(image, options).find("scale"), std::string::npos) << scale;
  }
  OverlayOptions tiny;
  tiny.scale = 0.01;
  EXPECT_NE(error_for(image, tiny).find("leaves nothing of the 10x10 image"), std::string::npos);
  OverlayOptions no_gate;
  no_gate.gate_chi2 = 0.0;
  EXPECT_NE(error_for(image, no_gate).find("gate_chi2"), std::string::npos);
}

// The number of rows from the top that differ from the untouched grey image: the legend band.
int legend_band_height(const cv::Mat& overlay, uchar grey) {
  int rows = 0;
  while (rows < overlay.rows && cv::countNonZero(overlay.row(rows).reshape(1) != grey) > 0) ++rows;
  return rows;
}

TEST(TrackingOverlay, LegendIsABandAtTheTopThatWrapsOnNarrowImages) {
  slam::FrameStats stats;
  stats.frame = 123;
  stats.degraded = true;
  stats.issues.few_inliers = true;
  const std::vector<FeatureObservation> observations{observation({100.0, 200.0}, MatchOutcome::Rejected)};
  const cv::Mat wide(240, 640, CV_8UC1, cv::Scalar(200));
  const cv::Mat narrow(240, 160, CV_8UC1, cv::Scalar(200));
  OverlayOptions options;
  options.draw_search_ellipses = false;
  const cv::Mat wide_overlay = draw_tracking_overlay(wide, {}, observations, stats, options);
  const cv::Mat narrow_overlay = draw_tracking_overlay(narrow, {}, {}, stats, options);
  const int wide_band = legend_band_height(wide_overlay, 200);
  const int narrow_band = legend_band_height(narrow_overlay, 200);
  EXPECT_GT(wide_band, 8);
  EXPECT_LT(wide_band, 60);
  EXPECT_GT(narrow_band, wide_band) << "the entries wrap onto more lines";
  EXPECT_LT(cv::mean(wide_overlay.row(1))[0], 100.0) << "the band is darkened";
  EXPECT_EQ(cv::countNonZero(narrow_overlay.rowRange(narrow_band, narrow.rows).reshape(1) != 200), 0);
  EXPECT_EQ(wide_overlay.at<cv::Vec3b>(200, 100), bgr(outcome_colour(MatchOutcome::Rejected)))
      << "below the band the features are drawn as without it";

  // The state is written in yellow when degraded, white when tracking.
  const auto yellow_pixels = [](const cv::Mat& overlay) {
    cv::Mat yellow;
    cv::inRange(overlay, cv::Scalar(0, 200, 200), cv::Scalar(80, 255, 255), yellow);
    return cv::countNonZero(yellow);
  };
  EXPECT_GT(yellow_pixels(wide_overlay), 0);
  stats.degraded = false;
  stats.issues = {};
  EXPECT_EQ(yellow_pixels(draw_tracking_overlay(wide, {}, observations, stats, options)), 0);
}

// Each test writes under the build tree (kept after the run for a look) in a folder of its own.
class OverlaySinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(KAZESLAM_VIZ_TEST_OUTPUT_DIR) / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // A frame with every kind of mark, so that the files left behind show what the overlay looks like.
  static cv::Mat example_overlay(std::size_t frame) {
    cv::Mat image(120, 160, CV_8UC1);
    cv::randu(image, 60, 120);
    const std::vector<cv::KeyPoint> detections{cv::KeyPoint(20.0f, 100.0f, 7.0f), cv::KeyPoint(140.0f, 60.0f, 7.0f)};
    const double shift = static_cast<double>(frame);
    const Eigen::Matrix2d identity = Eigen::Matrix2d::Identity();
    const std::vector<FeatureObservation> observations{
        observation({40.0 + shift, 60.0}, MatchOutcome::LowInnovationInlier, Eigen::Vector2d(41.0 + shift, 61.0),
                    4.0 * identity),
        observation({80.0, 80.0}, MatchOutcome::Rescued, Eigen::Vector2d(86.0, 78.0), 9.0 * identity),
        observation({110.0, 90.0}, MatchOutcome::Rejected, Eigen::Vector2d(120.0, 98.0), 6.0 * identity),
        observation({60.0, 100.0}, MatchOutcome::NotFound, std::nullopt, Eigen::Vector2d(20.0, 5.0).asDiagonal()),
        observation({130.0, 40.0}, MatchOutcome::NotSearched, std::nullopt, 200.0 * identity)};
    slam::FrameStats stats;
    stats.frame = frame;
    OverlayOptions options;
    options.scale = 2.0;
    return draw_tracking_overlay(image, detections, observations, stats, options);
  }

  fs::path dir_;
};

TEST(OverlayFileName, IsZeroPaddedToSortInFrameOrder) {
  EXPECT_EQ(overlay_file_name(0), "frame_000000.png");
  EXPECT_EQ(overlay_file_name(123), "frame_000123.png");
  EXPECT_EQ(overlay_file_name(1234567), "frame_1234567.png");
}

TEST_F(OverlaySinkTest, WritesNumberedPngFilesIntoAFolderItCreates) {
  OverlaySinkOptions options;
  options.directory = dir_ / "nested" / "overlays";
  const cv::Mat last = example_overlay(123);
  {
    OverlaySink sink(options);
    for (std::size_t frame = 0; frame < 2; ++frame) sink.write(frame, example_overlay(frame));
    sink.write(123, last);
  }
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(options.directory)) names.insert(entry.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"frame_000000.png", "frame_000001.png", "frame_000123.png"}));
  const cv::Mat read_back = cv::imread((options.directory / "frame_000123.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(read_back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(read_back, last, cv::NORM_INF), 0.0) << "PNG is lossless";
}

TEST_F(OverlaySinkTest, VideoReopensWithEveryFrame) {
  OverlaySinkOptions options;
  options.video = dir_ / "clips" / "overlay.avi";
  options.video_fps = 15.0;
  constexpr int kFrames = 7;
  {
    OverlaySink sink(options);
    for (int frame = 0; frame < kFrames; ++frame) {
      sink.write(static_cast<std::size_t>(frame), cv::Mat(48, 64, CV_8UC3, cv::Scalar(30.0 * frame, 100, 200)));
    }
  }
  cv::VideoCapture capture(options.video.string());
  ASSERT_TRUE(capture.isOpened()) << options.video;
  EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_COUNT)), kFrames);
  EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), 15.0, 1e-6);
  int decoded = 0;
  for (cv::Mat frame; capture.read(frame); ++decoded) {
    EXPECT_EQ(frame.size(), cv::Size(64, 48));
    EXPECT_NEAR(cv::mean(frame)[0], 30.0 * decoded, 6.0) << "frame " << decoded << " (MJPG is lossy)";
  }
  EXPECT_EQ(decoded, kFrames);
}

TEST_F(OverlaySinkTest, VideoFramesKeepTheFirstSize) {
  OverlaySinkOptions options;
  options.video = dir_ / "overlay.avi";
  OverlaySink sink(options);
  sink.write(0, cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0)));
  const std::string error = test::message_of<std::invalid_argument>([&] { sink.write(1, cv::Mat(24, 32, CV_8UC3)); });
  EXPECT_NE(error.find("frame 1 is 32x24 but the video " + options.video.string() + " is 64x48"), std::string::npos)
      << error;
}

TEST_F(OverlaySinkTest, FoldersThatCannotBeCreatedAreNamed) {
  const fs::path blocker = dir_ / "a_file";
  std::ofstream(blocker) << "not a folder";
  OverlaySinkOptions options;
  options.directory = blocker / "overlays";
  const std::string error = test::message_of<std::runtime_error>([&] { OverlaySink sink(options); });
  EXPECT_NE(error.find("cannot create overlay directory " + options.directory.string()), std::string::npos) << error;

  OverlaySinkOptions video_options;
  video_options.video = blocker / "clips" / "overlay.avi";
  const std::string video_error = test::message_of<std::runtime_error>([&] { OverlaySink sink(video_options); });
  EXPECT_NE(video_error.find((blocker / "clips").string()), std::string::npos) << video_error;
}

TEST_F(OverlaySinkTest, FilesThatCannotBeWrittenAreNamed) {
  OverlaySinkOptions options;
  options.directory = dir_;
  OverlaySink sink(options);
  fs::create_directories(dir_ / overlay_file_name(5));  // a folder where the image should go
  const std::string error = test::message_of<std::runtime_error>([&] { sink.write(5, example_overlay(5)); });
  EXPECT_NE(error.find((dir_ / "frame_000005.png").string()), std::string::npos) << error;

  OverlaySinkOptions video_options;
  video_options.video = dir_ / "overlay.no_such_container";
  OverlaySink video_sink(video_options);
  const std::string video_error = test::message_of<std::runtime_error>([&] { video_sink.write(0, example_overlay(0)); });
  EXPECT_NE(video_error.find("cannot open overlay video " + video_options.video.string()), std::string::npos)
      << video_error;
}

TEST_F(OverlaySinkTest, RejectsOverlaysThatAreNotBgrAndBadFrameRates) {
  OverlaySinkOptions options;
  options.directory = dir_;
  OverlaySink sink(options);
  EXPECT_NE(test::message_of<std::invalid_argument>([&] { sink.write(0, cv::Mat(4, 4, CV_8UC1)); }).find("CV_8UC1"),
            std::string::npos);
  EXPECT_NE(test::message_of<std::invalid_argument>([&] { sink.write(0, cv::Mat()); }).find("empty"), std::string::npos);

  options.video = dir_ / "overlay.avi";
  options.video_fps = 0.0;
  EXPECT_NE(test::message_of<std::invalid_argument>([&] { OverlaySink bad(options); }).find("fps"), std::string::npos);
}

TEST_F(OverlaySinkTest, WindowNeedsADisplayAndIsOtherwiseSilentlyLeftOut) {
  {
    const test::ScopedEnvironmentVariable no_x11("DISPLAY", "");
    EXPECT_FALSE(display_available());
    OverlaySinkOptions options;
    options.directory = dir_;
    options.window = true;
    OverlaySink sink(options);
    EXPECT_FALSE(sink.shows_window());
    sink.write(0, example_overlay(0));
    EXPECT_TRUE(fs::exists(dir_ / "frame_000000.png"));
  }
  {
    const test::ScopedEnvironmentVariable x11("DISPLAY", ":0");
    EXPECT_TRUE(display_available());
  }
  // Qt 5's X11-only highgui aborts on a Wayland display without XWayland: no window then.
  const test::ScopedEnvironmentVariable no_x11("DISPLAY", nullptr);
  const test::ScopedEnvironmentVariable wayland("WAYLAND_DISPLAY", "wayland-0");
  EXPECT_FALSE(display_available());
}

}  // namespace
}  // namespace kazeslam::viz
