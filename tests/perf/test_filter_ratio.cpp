// The cost of one EKF frame against a fixed dense floating-point workload, so that the floor follows what
// this machine's FPU delivers today rather than an absolute time (docs/performance.md, "Timing regression
// tests").
#include <gtest/gtest.h>

#include <cstddef>
#include <random>

#include <Eigen/Core>
#include <tbb/task_arena.h>

#include "perf/ratio_harness.hpp"
#include "support/filter_world.hpp"

namespace kazeslam::slam {
namespace {

// C += A B with fixed square matrices of doubles, through the same Eigen and compiler flags as the filter,
// whose covariance update is the same kind of dense product. The size makes it about as long as one filter
// frame, so that both sides meet the same noise.
class FixedMatrixProduct {
 public:
  static constexpr Eigen::Index kSize = 208;

  void run() { product_.noalias() += left_ * right_; }

 private:
  // Entries 1 / kSize: the product grows by 1 / kSize a call, far from overflow however long the test.
  Eigen::MatrixXd left_ = Eigen::MatrixXd::Constant(kSize, kSize, 1.0 / kSize);
  Eigen::MatrixXd right_ = left_;
  Eigen::MatrixXd product_ = Eigen::MatrixXd::Zero(kSize, kSize);
};

TEST(FilterRatio, RansacUpdateAgainstFixedMatrixProduct) {
  const PinholeCamera camera = test::freiburg1_camera();
  test::FilterWorld world = test::make_filter_world(50, false, camera);
  std::mt19937_64 random(2);
  std::size_t frame = 0;
  FixedMatrixProduct product;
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
  // (2026-12-24): 1.26-1.29x in 64 runs over an hour, 4 of them beside a busy loop, both sides steady (0.72-0.74
  // against 0.93-0.94 ms), but those ran in one process after the detect checks; alone in its process, as
  // ctest runs it, 1.19-1.20x in 9 (both sides 15-20% slower: 0.89-0.90 against 1.06-1.07 ms). A 30% slower
  // filter: 0.99x after the detect checks (10 runs; perf.injected_slowdown_30_is_caught runs them so),
  // 0.91-0.92x alone (4). The floor leaves 10% below the smallest ratio alone and 8% above the slowed.
  // In clean-clone CI runs on the same host in a loaded state the product took 1.8-3.8 ms and the filter
  // 1.7-2.4: 1.23-1.49x alone, and 30% slower 0.97-0.98x twice but 1.25x once (the product at 3.8 ms),
  // above the floor. No floor separates 30% or 50% in both states, so the floor leaves 10% below the
  // smallest ratio and catches a 4x slowdown (at most 1.62 / 4 = 0.41x, 1.62x the largest unslowed
  // ratio that 1.25x implies).
  // On one thread, as the matrix product: the covariance update's parallel loops would add the TBB
  // workers' hand-offs to the CPU time (1.03-1.08x measured with two threads), a cost of the schedule
  // rather than of the filter's code.
  tbb::task_arena one_thread(1);
  test::expect_ratio_at_least_floor(
      {"1-point RANSAC filter frame, 50 inverse-depth features, 1 thread, vs fixed 208x208 matrix product",
       {{"GenuineIntel AVX3 6/106", 1.0, 3.0},
        {"GenuineIntel AVX3", 1.12},
        {"AuthenticAMD AVX2", 0.98, 0.5},
        {"AuthenticAMD AVX3 25/17", 1.07, 3.0}},
       201},
      [&] { one_thread.execute([&] { test::predict_and_ransac_update(world, camera, ++frame, random); }); },
      [&] { product.run(); });
}

}  // namespace
}  // namespace kazeslam::slam
