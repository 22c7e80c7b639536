// The cpu backend's independence of the thread count, of repetition and of size changes (its agreement with
// the reference backend is in test_backend_agreement.cpp).
#include <gtest/gtest.h>

#include "kazeslam/scalespace/detector.hpp"
#include "support/backend_agreement.hpp"
#include "support/test_data.hpp"
#include "support/test_images.hpp"

namespace kazeslam::scalespace {
namespace {

using test::identical;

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
