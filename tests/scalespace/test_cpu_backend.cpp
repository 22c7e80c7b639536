// The cpu backend's independence of the thread count, its keeping to a single thread, its agreement with
// the reference on every compiled instruction set and on levels narrower than its kernels, and its
// independence of repetition and of size changes
// (its agreement with the reference on the test images is in test_backend_agreement.cpp).
#include <gtest/gtest.h>

#include "kazeslam/scalespace/detector.hpp"
#include "support/backend_agreement.hpp"
#include "support/cpu_clock.hpp"
#include "support/instruction_sets.hpp"
#include "support/test_data.hpp"
#include "support/test_images.hpp"

namespace kazeslam::scalespace {
namespace {

using test::identical;

// Nor on which levels take turns in shared buffers, which depends on the thread count (the levels whose
// responses run in the chain) and on keep_levels.
TEST(CpuBackend, ResultsDoNotDependOnTheThreadCount) {
  const cv::Mat image = test::textured_image(640, 480);
  Detector one({}, BackendKind::Cpu, 1);
  Detector two({}, BackendKind::Cpu, 2);
  Detector many({}, BackendKind::Cpu, 7);
  const Keypoints a = one.detect(image);
  EXPECT_TRUE(identical(a, two.detect(image)));
  EXPECT_TRUE(identical(a, many.detect(image)));
  for (Detector* detector : {&one, &many}) {
    detector->keep_levels(true);
    EXPECT_TRUE(identical(a, detector->detect(image)));
  }
  for (std::size_t i = 0; i < one.plan()->level_count(); ++i) {
    EXPECT_EQ(cv::norm(one.backend().level(i).evolved, many.backend().level(i).evolved, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(one.backend().level(i).response, many.backend().level(i).response, cv::NORM_INF), 0.0);
  }
}

// A one-thread detector does all its work on the calling thread: what the process's other threads spend
// meanwhile is only the odd idle spin of earlier tests' workers. (TBB gives a thread of its own to an
// enqueued task even in a one-thread arena; the backend once ran a tenth of its work on it.)
TEST(CpuBackend, OneThreadMeansOneThread) {
  const cv::Mat image = test::textured_image(640, 480);
  Detector detector({}, BackendKind::Cpu, 1);
  detector.detect(image);
  const double process_start = test::now_ms(test::TimeBase::ProcessCpu);
  const double caller_start = test::now_ms(test::TimeBase::CallerThreadCpu);
  for (int i = 0; i < 10; ++i) detector.detect(image);
  const double caller = test::now_ms(test::TimeBase::CallerThreadCpu) - caller_start;
  const double others = test::now_ms(test::TimeBase::ProcessCpu) - process_start - caller;
  EXPECT_LT(others, 0.05 * caller) << "other threads: " << others << " ms of CPU time, the caller: " << caller;
}

// Every instruction set the binary was compiled for and this CPU runs (here AVX3, AVX2, SSE4, SSSE3 and
// the scalar fallback) meets the agreement criteria with the reference: the kernels' vector-width cases
// (lane tails, capped widths) and their estimate-based reciprocals and emulated multiply-adds differ per
// set. At 640x480: at 320x240 the 109 keypoints make the 1% criteria a matter of one or two near-ties
// (SSSE3 and the scalar fallback found 107 there, recall 97%).
TEST(CpuBackend, EveryCompiledInstructionSetAgreesWithTheReference) {
  const cv::Mat image = test::textured_image(640, 480);
  Detector reference({}, BackendKind::Reference, 1);
  const Keypoints expected = reference.detect(image);
  test::on_every_instruction_set([&](const char* name) {
    EXPECT_STREQ(cpu_simd_target(), name);
    Detector cpu({}, BackendKind::Cpu, 2);
    cpu.keep_levels(true);
    test::expect_keypoints_agree(cpu.detect(image), expected);
    test::expect_levels_agree(cpu, reference);
  });
}

// The levels of a tiny image are narrower than their second-derivative kernels (a 9x7 image, whose last
// level's kernels are 17 pixels wide), so the border rules mirror more than once there: the composed
// kernels must still give AKAZE's response, which mirrors each first derivative on its own.
TEST(CpuBackend, LevelsNarrowerThanTheirKernelsAgreeWithTheReference) {
  const cv::Mat image = test::textured_image(9, 7);
  DetectorOptions options;
  options.border_margin = 0.0f;
  Detector cpu(options, BackendKind::Cpu, 2);
  Detector reference(options, BackendKind::Reference, 1);
  cpu.keep_levels(true);
  cpu.detect(image);
  reference.detect(image);
  const LevelGeometry& deepest = cpu.plan()->levels.back();
  ASSERT_LT(std::min(deepest.width, deepest.height), 2 * deepest.derivative_radius);
  test::expect_levels_agree(cpu, reference);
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
