// Bad input gets a clear exception or a defined result, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kazeslam/scalespace/detector.hpp"
#include "kazeslam/scalespace/feature2d.hpp"
#include "support/exception_message.hpp"
#include "support/opencl_available.hpp"
#include "support/test_images.hpp"

namespace kazeslam::scalespace {
namespace {

class BadInput : public ::testing::TestWithParam<BackendKind> {};

TEST_P(BadInput, EmptyAndWrongTypesThrow) {
  Detector detector({}, GetParam(), 1);
  EXPECT_NE(test::message_of<std::invalid_argument>([&] { detector.detect(cv::Mat()); }).find("empty"), std::string::npos);
  EXPECT_NE(test::message_of<std::invalid_argument>([&] { detector.detect(cv::Mat(10, 10, CV_64F, 0.5)); }).find("depth"), std::string::npos);
  EXPECT_NE(test::message_of<std::invalid_argument>([&] { detector.detect(cv::Mat(10, 10, CV_8UC2)); }).find("channels"), std::string::npos);
  cv::Mat1f nan_image(20, 20, 0.5f);
  nan_image(3, 4) = std::numeric_limits<float>::quiet_NaN();
  const std::string nan_message = test::message_of<std::invalid_argument>([&] { detector.detect(nan_image); });
  EXPECT_NE(nan_message.find("NaN"), std::string::npos);
  EXPECT_NE(nan_message.find("pixel (4, 3)"), std::string::npos) << nan_message;
  EXPECT_NE(test::message_of<std::invalid_argument>([&] { detector.detect(cv::Mat1b(20, 20), cv::Mat1b(10, 10)); }).find("mask"), std::string::npos);
}

// Float images hold values in [0, 1], as 8- and 16-bit images are scaled to. Values near the largest float
// overflowed the derivatives to infinities, with which the cpu backend's histogram indexed past its end
// (tests/fuzz/corpus/detector/crash_huge_float_values); a float image of 8-bit values would detect noise.
TEST_P(BadInput, FloatValuesOutsideTheUnitRangeAreRefusedNamingValueAndPixel) {
  Detector detector({}, GetParam(), 1);
  cv::Mat1f eight_bit(20, 20, 128.0f);
  const std::string message = test::message_of<std::invalid_argument>([&] { detector.detect(eight_bit); });
  EXPECT_NE(message.find("outside [0, 1]: 128 at pixel (0, 0)"), std::string::npos) << message;
  cv::Mat3f colour(20, 20, cv::Vec3f(0.5f, 0.5f, 0.5f));
  colour(7, 5) = cv::Vec3f(0.5f, -1e30f, 0.5f);
  const std::string colour_message = test::message_of<std::invalid_argument>([&] { detector.detect(colour); });
  EXPECT_NE(colour_message.find("-1e+30 at pixel (5, 7)"), std::string::npos) << colour_message;
  cv::Mat1f above_one(20, 20, 0.5f);
  above_one(2, 9) = std::nextafter(1.0f, 2.0f);
  const std::string above_message = test::message_of<std::invalid_argument>([&] { detector.detect(above_one); });
  EXPECT_NE(above_message.find("at pixel (9, 2)"), std::string::npos) << above_message;
  // Both ends belong to the range, and so does -0 (which the check's fast pass, comparing bits, sends on
  // to the exact one).
  cv::Mat1f bounds(20, 20, 0.0f);
  bounds(cv::Rect(5, 5, 10, 10)) = 1.0f;
  bounds(1, 1) = -0.0f;
  EXPECT_NO_THROW(detector.detect(bounds));
  EXPECT_NO_THROW(detector.detect(cv::Mat3f(20, 20, cv::Vec3f(1.0f, 1.0f, 1.0f))));
}

TEST_P(BadInput, TinyImagesGiveNoKeypoints) {
  Detector detector({}, GetParam(), 1);
  for (int size : {1, 2, 3, 7}) {
    cv::Mat1b image(size, size);
    cv::randu(image, 0, 255);
    EXPECT_TRUE(detector.detect(image).empty()) << size << "x" << size;
  }
  DetectorOptions no_border;
  no_border.border_margin = 0.0f;
  Detector small(no_border, GetParam(), 1);
  cv::Mat1b image(7, 7, uchar{0});
  image(3, 3) = 255;
  EXPECT_NO_THROW(small.detect(image));
}

// Levels narrower than twice their border but taller than it have rows to search and no columns (the
// cpu backend once read past such rows: a crash on 73x101).
TEST_P(BadInput, NarrowAndTallImagesWork) {
  Detector detector({}, GetParam(), 1);
  for (const cv::Size size : {cv::Size(73, 101), cv::Size(16, 100), cv::Size(1, 60), cv::Size(100, 500),
                              cv::Size(60, 1), cv::Size(500, 100)}) {
    const cv::Mat image = test::textured_image(size.width, size.height);
    Keypoints keypoints;
    ASSERT_NO_THROW(keypoints = detector.detect(image)) << size.width << "x" << size.height;
    for (const Keypoint& k : keypoints) {
      EXPECT_TRUE(k.x >= 0.0f && k.x < size.width && k.y >= 0.0f && k.y < size.height)
          << size.width << "x" << size.height << ": (" << k.x << ", " << k.y << ")";
    }
  }
}

TEST_P(BadInput, FlatImageGivesNoKeypoints) {
  Detector detector({}, GetParam(), 1);
  EXPECT_TRUE(detector.detect(cv::Mat1b(64, 96, uchar{128})).empty());
  EXPECT_FLOAT_EQ(detector.backend().contrast_factor(), 0.03f);
}

INSTANTIATE_TEST_SUITE_P(Backends, BadInput, ::testing::Values(BackendKind::Reference, BackendKind::Cpu),
                         [](const auto& test_info) { return std::string(to_string(test_info.param)); });

// Backends are called directly too (tests, tools): an image of another type or size than the plan's is
// refused, naming it.
TEST(BadInput, ABackendRefusesImagesThatAreNotThePlans) {
  std::vector<BackendKind> kinds = {BackendKind::Reference, BackendKind::Cpu};
  if (test::have_opencl()) kinds.push_back(BackendKind::OpenCL);
  const ScaleSpacePlan plan = make_plan({}, 64, 48);
  for (BackendKind kind : kinds) {
    SCOPED_TRACE(to_string(kind));
    const auto backend = make_backend(kind);
    StageTimes times;
    const std::string type = test::message_of<std::invalid_argument>(
        [&] { backend->compute(plan, cv::Mat(48, 64, CV_16UC1, cv::Scalar(0)), times); });
    EXPECT_NE(type.find("CV_32FC1 or CV_8UC1"), std::string::npos) << type;
    const std::string size =
        test::message_of<std::invalid_argument>([&] { backend->compute(plan, cv::Mat1b(48, 63), times); });
    EXPECT_NE(size.find("63x48, the plan's 64x48"), std::string::npos) << size;
  }
}

TEST(BadInput, InvalidOptionsAndThreadsThrow) {
  DetectorOptions nan_threshold;
  nan_threshold.threshold = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(test::message_of<std::invalid_argument>([&] { Detector d(nan_threshold); }).find("threshold"), std::string::npos);
  DetectorOptions zero_threshold;
  zero_threshold.threshold = 0.0f;
  EXPECT_THROW(Detector{zero_threshold}, std::invalid_argument);
  DetectorOptions inf_sigma;
  inf_sigma.sigma0 = std::numeric_limits<float>::infinity();
  EXPECT_THROW(Detector{inf_sigma}, std::invalid_argument);
  EXPECT_THROW(Detector({}, BackendKind::Cpu, -1), std::invalid_argument);
  // TBB itself crashed on INT_MAX threads.
  EXPECT_NE(test::message_of<std::invalid_argument>([] {
              Detector d({}, BackendKind::Cpu, std::numeric_limits<int>::max());
            }).find("2147483647"),
            std::string::npos);
  EXPECT_THROW(parse_backend("gpu"), std::invalid_argument);
  EXPECT_THROW(parse_diffusivity("g3"), std::invalid_argument);
}

TEST(BadInput, VeryLargeImageWorks) {
  cv::Mat1b image(3000, 4000);
  cv::randu(image, 0, 255);
  Detector detector({}, BackendKind::Cpu, 2);
  EXPECT_NO_THROW(detector.detect(image));
  EXPECT_EQ(detector.plan()->level_count(), 16u);
}

TEST(Feature2D, MatchesTheDetectorAndHonoursTheMask) {
  const cv::Mat image = test::textured_image(320, 240);
  Detector detector({}, BackendKind::Cpu, 1);
  const Keypoints direct = detector.detect(image);
  cv::Ptr<cv::Feature2D> feature2d = AkazeFeature2D::create({}, BackendKind::Cpu, 1);
  std::vector<cv::KeyPoint> keypoints;
  feature2d->detect(image, keypoints);
  ASSERT_EQ(keypoints.size(), direct.size());
  ASSERT_FALSE(keypoints.empty());
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    EXPECT_EQ(keypoints[i].pt.x, direct[i].x);
    EXPECT_EQ(keypoints[i].class_id, direct[i].level);
  }
  cv::Mat1b left_half = cv::Mat1b::zeros(image.size());
  left_half.colRange(0, 160).setTo(255);
  feature2d->detect(image, keypoints, left_half);
  EXPECT_FALSE(keypoints.empty());
  for (const cv::KeyPoint& kp : keypoints) EXPECT_LT(kp.pt.x, 160.5f);
  EXPECT_LT(keypoints.size(), direct.size());
}

TEST(MaxKeypoints, KeepsTheStrongest) {
  const cv::Mat image = test::textured_image(320, 240);
  Detector all({}, BackendKind::Cpu, 1);
  Keypoints everything = all.detect(image);
  DetectorOptions options;
  options.max_keypoints = 25;
  Detector capped(options, BackendKind::Cpu, 1);
  const Keypoints strongest = capped.detect(image);
  ASSERT_EQ(strongest.size(), 25u);
  std::sort(everything.begin(), everything.end(), [](auto& a, auto& b) { return a.response > b.response; });
  float weakest_kept = strongest[0].response;
  for (const Keypoint& kp : strongest) weakest_kept = std::min(weakest_kept, kp.response);
  EXPECT_EQ(weakest_kept, everything[24].response);
}

}  // namespace
}  // namespace kazeslam::scalespace
