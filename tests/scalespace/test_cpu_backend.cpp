// The cpu backend against the reference backend, level by level and keypoint by keypoint, and its
// independence of the thread count.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "kazeslam/scalespace/detector.hpp"
#include "support/keypoint_matching.hpp"
#include "support/test_data.hpp"
#include "support/test_images.hpp"

namespace kazeslam::scalespace {
namespace {

// Tolerances. Both backends compute in float32 but associate the sums differently (the cpu backend
// filters vertically first and uses fused multiply-adds), which changes results by a few ulp per
// operation. The FED scheme is a contraction (maximum principle, tau <= 0.25), so rounding differences
// do not grow over its 166 steps: the evolved images, in [0, 1], agree to about 1e-6 and we allow 2e-5.
// The response is a product of second derivatives, so its error is relative to the largest response
// of the level; we allow 1e-4 of it. Keypoints: the criteria of the issue.
constexpr double kEvolvedTolerance = 2e-5;
constexpr double kResponseRelativeTolerance = 1e-4;

cv::Mat graf_640x480() {
  const cv::Mat grey = test::load_grey(test::opencv_samples_dir() / "graf1.png");
  if (grey.empty()) return grey;
  cv::Mat resized;
  cv::resize(grey, resized, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
  return resized;
}

void expect_levels_agree(const Detector& cpu, const Detector& reference) {
  ASSERT_EQ(cpu.plan()->level_count(), reference.plan()->level_count());
  EXPECT_NEAR(cpu.backend().contrast_factor(), reference.backend().contrast_factor(),
              1e-5 * reference.backend().contrast_factor());
  for (std::size_t i = 0; i < cpu.plan()->level_count(); ++i) {
    const LevelImages& a = cpu.backend().level(i);
    const LevelImages& b = reference.backend().level(i);
    EXPECT_LE(cv::norm(a.smoothed, b.smoothed, cv::NORM_INF), kEvolvedTolerance) << "smoothed, level " << i;
    EXPECT_LE(cv::norm(a.evolved, b.evolved, cv::NORM_INF), kEvolvedTolerance) << "evolved, level " << i;
    const double scale = std::max(1e-12, cv::norm(b.response, cv::NORM_INF));
    EXPECT_LE(cv::norm(a.response, b.response, cv::NORM_INF) / scale, kResponseRelativeTolerance)
        << "response, level " << i;
  }
}

void expect_keypoints_agree(const Keypoints& cpu, const Keypoints& reference) {
  const double recall = test::fraction_found(test::points_of(reference), test::points_of(cpu), 0.5f, true);
  EXPECT_GE(recall, 0.99) << "reference " << reference.size() << ", cpu " << cpu.size();
  EXPECT_LE(test::relative_difference(cpu.size(), reference.size()), 0.01)
      << "reference " << reference.size() << ", cpu " << cpu.size();
}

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

bool identical(const Keypoints& a, const Keypoints& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].response != b[i].response || a[i].level != b[i].level) {
      return false;
    }
  }
  return true;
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
