// The cost of one EKF frame against a fixed dense floating-point workload, so that the floor follows what
// this machine's FPU delivers today rather than an absolute time (docs/performance.md, "Timing regression
// tests").
#include <gtest/gtest.h>

#include "perf/ratio_harness.hpp"
#include "perf/ratio_workloads.hpp"

namespace kazeslam::slam {
namespace {

TEST(FilterRatio, RansacUpdateAgainstFixedMatrixProduct) {
  test::FilterFrameAgainstFixedMatrixProduct pair;
  // Measured with the dispatched covariance kernel. GenuineIntel AVX3: 1.27-1.28x in 4 runs at load 3
  // (before it, with Eigen's SSE2 product, 0.88-0.96x in 49 runs, about 5% lower at load 6 to 7.6 than
  // at 1 to 4); a 30% slower filter 1.00-1.01x (at most 1.28 / 1.3 = 0.98x, 1.03x if a quiet machine gives
  // 5% more); the floor leaves about 9% on either side. AuthenticAMD AVX2 (2026-12-17): 1.09-1.27x in 9
  // runs, both sides' times drifting up to 2x over minutes; a 30% slower filter 0.86-1.00x, within that
  // drift, so the floor there leaves 10% below the smallest ratio and catches a 50% slowdown (at most
  // 1.27 / 1.5 = 0.85x). GenuineIntel AVX3 6/106 (2026-12-23): 1.13-1.33x in 34 runs, 4 beside a busy
  // loop, and a 30% slower filter 0.94-1.17x in 23: in a phase of the host the product took 1.5 times
  // its usual time while the filter did not, which puts the unslowed ratio up to 1.52x and a 50%
  // slowdown up to 1.01x. No floor separates 30% or 50% there with a margin; the floor leaves 12% below
  // the smallest ratio and catches a 4x slowdown (at most 1.52 / 4 = 0.38x). AuthenticAMD AVX3 25/17
  // (2026-12-24): 1.26-1.29x in 64 runs over an hour, 4 of them beside a busy loop, both sides steady
  // (0.72-0.74 against 0.93-0.94 ms), but those ran in one process after the detect checks; alone in its
  // process, as ctest runs it, 1.19-1.20x in 9 (both sides 15-20% slower: 0.89-0.90 against 1.06-1.07 ms).
  // A 30% slower filter: 0.99x after the detect checks (10 runs; perf.injected_slowdown_30_is_caught runs
  // them so), 0.91-0.92x alone (4). The floor leaves 10% below the smallest ratio alone and 8% above the
  // slowed.
  // In clean-clone CI runs on the same host in a loaded state the product took 1.8-3.8 ms and the filter
  // 1.7-2.4: 1.23-1.49x alone, and 30% slower 0.97-0.98x twice but 1.25x once (the product at 3.8 ms),
  // above the floor. No floor separates 30% or 50% in both states, so the floor leaves 10% below the
  // smallest ratio and catches a 4x slowdown (at most 1.62 / 4 = 0.41x, 1.62x the largest unslowed
  // ratio that 1.25x implies).
  test::expect_ratio_at_least_floor(
      {"1-point RANSAC filter frame, 50 inverse-depth features, 1 thread, vs fixed 208x208 matrix product",
       {{"GenuineIntel AVX3 6/106", 1.0, 3.0},
        {"GenuineIntel AVX3", 1.12},
        {"AuthenticAMD AVX2", 0.98, 0.5},
        {"AuthenticAMD AVX3 25/17", 1.07, 3.0}},
       201},
      [&] { pair.candidate(); }, [&] { pair.baseline(); });
}

}  // namespace
}  // namespace kazeslam::slam
