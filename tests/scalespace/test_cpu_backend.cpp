// The cpu backend against the reference backend, level by level and keypoint by keypoint, and its
// independence of the thread count.
#include <gtest/gtest.h>

#include "kazeslam/scalespace/detector.hpp"
#include "support/backend_agreement.hpp"
#include "support/test_data.hpp"
#include "support/test_images.hpp"

namespace kazeslam::scalespace {
namespace {

using test::expect_keypoints_agree;
using test::expect_levels_agree;
using test::graf_640x480;
using test::identical;

TEST(CpuBackend, MatchesReferenceOnGraf) {
  const cv::Mat image = graf_640x480();
  KAZESLAM_SKIP_IF_MISSING(image, test::opencv_samples_dir() / "graf1.png");
  Detector cpu({}, BackendKind::Cpu, 2);
  Detector reference({}, BackendKind::Reference, 1);
  const Keypoints a = cpu.detect(image);
  const Keypoints b = reference.detect(image);
  expect_levels_agree(cpu, reference);
  expect_keypoints_agree(a, b);
}

class CpuBackendOptions : public ::testing::TestWithParam<Diffusivity> {};

TEST_P(CpuBackendOptions, MatchesReferenceForEveryDiffusivity) {
  DetectorOptions options;
  options.diffusivity = GetParam();
  options.border_margin = 0.0f;
  const cv::Mat image = test::textured_image(331, 247);  // odd sizes exercise the non-integer area halving
  Detector cpu(options, BackendKind::Cpu, 2);
  Detector reference(options, BackendKind::Reference, 1);
  const Keypoints a = cpu.detect(image);
  const Keypoints b = reference.detect(image);
  expect_levels_agree(cpu, reference);
  expect_keypoints_agree(a, b);
  EXPECT_GT(b.size(), 10u);
}

INSTANTIATE_TEST_SUITE_P(AllDiffusivities, CpuBackendOptions,
                         ::testing::Values(Diffusivity::PeronaMalikG1, Diffusivity::PeronaMalikG2,
                                           Diffusivity::Weickert, Diffusivity::Charbonnier),
                         [](const auto& test_info) { return std::string(to_string(test_info.param)); });

TEST(CpuBackend, OtherOptionsMatchReference) {
  DetectorOptions options;
  options.octaves = 3;
  options.sublevels = 3;
  options.sigma0 = 2.0f;
  options.threshold = 0.0005f;
  options.derivative_factor = 1.2f;
  options.subpixel = false;
  options.border_margin = 2.0f;
  const cv::Mat image = test::textured_image(256, 200);
  Detector cpu(options, BackendKind::Cpu, 2);
  Detector reference(options, BackendKind::Reference, 1);
  const Keypoints a = cpu.detect(image);
  const Keypoints b = reference.detect(image);
  expect_levels_agree(cpu, reference);
  expect_keypoints_agree(a, b);
}

TEST(CpuBackend, ResultsDoNotDependOnTheThreadCount) {
  const cv::Mat image = test::textured_image(640, 480);
  Detector one({}, BackendKind::Cpu, 1);
  Detector two({}, BackendKind::Cpu, 2);
  Detector many({}, BackendKind::Cpu, 7);
  const Keypoints a = one.detect(image);
  EXPECT_TRUE(identical(a, two.detect(image)));
  EXPECT_TRUE(identical(a, many.detect(image)));
  for (std::size_t i = 0; i < one.plan()->level_count(); ++i) {
    EXPECT_EQ(cv::norm(one.backend().level(i).evolved, many.backend().level(i).evolved, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(one.backend().level(i).response, many.backend().level(i).response, cv::NORM_INF), 0.0);
  }
}

TEST(CpuBackend, RepeatedAndResizedDetectionsAreIdentical) {
  const cv::Mat large = test::textured_image(640, 480);
  const cv::Mat small = test::textured_image(320, 240);
  Detector detector({}, BackendKind::Cpu, 2);
  const Keypoints first = detector.detect(large);
  EXPECT_TRUE(identical(first, detector.detect(large)));
  const Keypoints small_first = detector.detect(small);
  EXPECT_TRUE(identical(first, detector.detect(large)));
  Detector fresh({}, BackendKind::Cpu, 2);
  EXPECT_TRUE(identical(small_first, fresh.detect(small)));
}

}  // namespace
}  // namespace kazeslam::scalespace
