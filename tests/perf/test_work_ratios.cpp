// How many times fewer instructions the cpu backend and the filter execute than their baselines, the
// pairs of the timing checks, counted by callgrind against committed floors (tests/perf/work_harness.hpp,
// docs/performance.md, "Work regression tests").
#include <gtest/gtest.h>

#include "perf/ratio_workloads.hpp"
#include "perf/work_harness.hpp"
#include "support/test_data.hpp"

namespace kazeslam::test {
namespace {

TEST(WorkRatio, CpuDetectAgainstOpenCvAkaze) {
  const cv::Mat image = graf_640x480();
  KAZESLAM_SKIP_IF_MISSING(image, graf1_path());
  CpuDetectAgainstOpenCvAkaze pair(image);
  // 7.006x (60.01 M against 420.44 M instructions, the same in three runs, 2026-12-24); with 30% more
  // instructions injected 5.39x. The floor leaves 12% below the ratio, for the updates of OpenCV, Highway
  // and the compiler that a Debian release brings, and 15% above the injected ratio. A real regression
  // tried once: with AVX2 disabled in Highway (hwy::DisableTargets) the cpu backend runs SSE4 code,
  // 134.98 M instructions, 3.12x.
  expect_work_ratio_at_least_floor(
      {"cpu detect vs OpenCV AKAZE, 640x480, 1 thread", {{"callgrind, x86-64 with AVX2", 6.2, 0.3}}},
      [&] { pair.candidate(); }, [&] { pair.baseline(); });
}

TEST(WorkRatio, CpuDetectAgainstReference) {
  const cv::Mat image = graf_640x480();
  KAZESLAM_SKIP_IF_MISSING(image, graf1_path());
  CpuDetectAgainstReference pair(image);
  // 53.99x (59.89 M against 3233.72 M instructions, 2026-12-24); 30% more injected 41.5x. The floor
  // leaves 12% below the ratio.
  expect_work_ratio_at_least_floor(
      {"cpu detect vs reference, 640x480, 1 thread", {{"callgrind, x86-64 with AVX2", 47.5, 0.3}}},
      [&] { pair.candidate(); }, [&] { pair.baseline(); });
}

TEST(WorkRatio, FilterFrameAgainstFixedMatrixProduct) {
  FilterFrameAgainstFixedMatrixProduct pair;
  expect_work_ratio_at_least_floor(
      {"1-point RANSAC filter frame, 50 inverse-depth features, 1 thread, vs fixed 208x208 matrix product",
       // 1.435x (10.64 M against 15.26 M instructions a call over 20 frames, the same in three runs,
       // 2026-12-24); 30% more injected 1.10x. The floor leaves 12% below the ratio.
       {{"callgrind, x86-64 with AVX2", 1.26, 0.3}},
       20},
      [&] { pair.candidate(); }, [&] { pair.baseline(); });
}

}  // namespace
}  // namespace kazeslam::test
