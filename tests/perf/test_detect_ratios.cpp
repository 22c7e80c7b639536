// How many times faster the cpu backend detects than OpenCV's AKAZE and than the reference backend, on
// one thread each, against committed floors (docs/performance.md, "Timing regression tests").
#include <gtest/gtest.h>

#include "perf/ratio_harness.hpp"
#include "perf/ratio_workloads.hpp"
#include "support/test_data.hpp"

namespace kazeslam::scalespace {
namespace {

// Both tests detect in graf1 at 640x480, the size of docs/performance.md's figures. At 320x240 the
// reference would take 35 ms instead of 150, but the ratios were no steadier: refilling the caches the
// baseline evicted is a larger part of the cpu backend's 3 ms there, and how long it takes depends on the
// other jobs.
TEST(DetectRatio, CpuAgainstOpenCvAkaze) {
  const cv::Mat image = test::graf_640x480();
  KAZESLAM_SKIP_IF_MISSING(image, test::graf1_path());
  test::CpuDetectAgainstOpenCvAkaze pair(image);
  // Measured, OpenCV's CPU time against ours:
  // - GenuineIntel AVX3 (2026-12-14, after the FED wavefront and the fused kernels), 12 runs, 4 of them
  //   beside a busy loop: 4.64-4.86x (OpenCV 42-44 ms, ours 8.7-9.3 ms: more than its 6.1 ms in a loop of
  //   its own, since each round first refills the caches the baseline evicted). The cpu backend has got
  //   faster since (2026-12-17: the selection's and the kernels' speedups, 12-20% on the AMD VM) and no
  //   Intel machine was at hand to measure it: the ratio can only have risen, so the floor still holds,
  //   but a 30% slowdown may no longer fall below it. Until it is re-measured it is committed to catch
  //   50%: at most 4.86 x 1.2 / 1.5 = 3.9x if ours got as much faster there as on the AMD VM (20%).
  // - AuthenticAMD AVX2 (an EPYC): 7.56-8.02x in 4 runs on 2026-12-17 morning (6.26-6.99x in 15 runs
  //   before that day's speedups), 30% slower 6.12-6.14x. After the afternoon's (composed second
  //   derivatives, levels sharing buffers, FED bands from a model; 2026-12-17 14:30), 12 runs: 7.49-9.31x
  //   (OpenCV 65-100 ms of CPU time, ours 7.7-11.5 ms), 30% slower 6.17-6.85x in 10. That leaves no floor
  //   with a margin on both sides (7.16-7.49x, under 5% each), so the floor is committed to catch 50%
  //   (at most 9.31 / 1.5 = 6.2x) and leaves 10% below the smallest ratio measured.
  // - GenuineIntel AVX3 6/106 (2026-12-23, an Intel host slower than the first for both sides, OpenCV
  //   most: 62-103 ms against ours 9.2-13 ms): 6.70-7.98x in 16 runs, 4 of them beside a busy loop,
  //   bimodal (OpenCV at 62-69 or at 88-103 ms), and 6.81-8.11x in 6 more in a noisier phase ten
  //   minutes later. A 30% slowdown gives at most 6.24x: a floor between would leave 3-4% on either
  //   side, too little for another phase of the host, so the floor catches 50% (at most 5.41x), 12%
  //   below the smallest ratio and 9% above the slowed ones.
  // - AuthenticAMD AVX3 25/17 (2026-12-24, an EPYC whose VM exposes AVX-512, which the cpu backend
  //   dispatches to): 7.03-7.60x in 60 runs, three sets of 20 over an hour (OpenCV 41-44 ms of CPU
  //   time, ours 5.6-6.0 ms), 7.21-7.37x in 4 more beside a busy loop; 30% slower 5.49-5.90x in 10.
  //   Then, in a clean-clone CI run on the same host in a loaded state (every CPU time 1.5-3.4 times
  //   longer), 9.26x (OpenCV 91 ms, ours 9.8 ms) and 30% slower 6.64x, above any floor that the quiet
  //   runs allow; 50% slower would give at most 6.2x there. No floor catches 30% or 50% in both states
  //   with a margin, so the floor leaves 12% below the smallest ratio and catches a 4x slowdown.
  test::expect_ratio_at_least_floor({"cpu detect vs OpenCV AKAZE, 640x480, 1 thread",
                                     {{"GenuineIntel AVX3 6/106", 5.9, 0.5},
                                      {"GenuineIntel AVX3", 4.2, 0.5},
                                      {"AuthenticAMD AVX2", 6.8, 0.5},
                                      {"AuthenticAMD AVX3 25/17", 6.2, 3.0}},
                                     31},
                                    [&] { pair.candidate(); }, [&] { pair.baseline(); });
}

TEST(DetectRatio, CpuAgainstReference) {
  const cv::Mat image = test::graf_640x480();
  KAZESLAM_SKIP_IF_MISSING(image, test::graf1_path());
  test::CpuDetectAgainstReference pair(image);
  // Measured on GenuineIntel AVX3 (2026-12-14): 17.24-17.98x in 12 runs, 4 of them beside a busy loop, so
  // a 30% slower cpu backend measured at most 13.83x; the floor leaves about 10% on either side. As
  // above, the cpu backend got faster since, with no Intel machine to re-measure on, so the floor is
  // committed to catch 50% there: at most 17.98 x 1.2 / 1.5 = 14.4x with the AMD VM's 20%. On AuthenticAMD AVX2
  // (2026-12-17) the reference's time drifts over minutes between 220 and 560 ms of CPU time while ours
  // stays within 10-15% (its many full-image passes stream from the L3 the VM shares): 22.2-39.4x in 21
  // runs before the speedups, 26.4-35.9x in 4 after, and up to 48x in a CI run (the reference at 503
  // ms, ours 10.4). No floor separates a 30%, 50%, 100% or even 150% slowdown from that drift (the
  // clean-clone run measured 19.4x with ours 2.5 times slower, above the floor); the floor there leaves
  // 14% below the smallest ratio and catches a 4x slowdown (a fraction of 3: at most 48 / 4 = 12x). On
  // GenuineIntel AVX3 6/106 (2026-12-23) the same: 22.98-24.77x in 16 runs over 6 minutes (the
  // reference 208-247 ms), then for minutes the reference at 300-500 ms and the ratio up to 38.2x, 30%
  // slower 19.4-31.7x in 8; the floor leaves 17% below the smallest ratio (22.80x) and catches a 4x
  // slowdown (at most 38.2 / 4 = 9.6x). On AuthenticAMD AVX3 25/17 (2026-12-24) the reference was
  // steadier (148-164 ms): 24.74-27.48x in 60 runs, 26.25-26.81x in 4 beside a busy loop; 30% slower
  // 20.11-21.44x in 10, too near for a floor between (5% above the slowed, 9% below the smallest), and
  // 50% slower 17.41-17.80x in 10. But with the host in a loaded state (a clean-clone CI run and the
  // runs after it: the reference 330-360 ms, ours 9-11 ms) 32.0-36.2x, and 50% slower 17.67x once and
  // 24.74x once, above the floor. So the floor catches a 4x slowdown (at most 36.2 / 4 = 9.1x), 15%
  // below the smallest ratio.
  test::expect_ratio_at_least_floor({"cpu detect vs reference, 640x480, 1 thread",
                                     {{"GenuineIntel AVX3 6/106", 19.0, 3.0},
                                      {"GenuineIntel AVX3", 15.5, 0.5},
                                      {"AuthenticAMD AVX2", 19.0, 3.0},
                                      {"AuthenticAMD AVX3 25/17", 21.0, 3.0}},
                                     11},
                                    [&] { pair.candidate(); }, [&] { pair.baseline(); });
}

}  // namespace
}  // namespace kazeslam::scalespace
