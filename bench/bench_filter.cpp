// Cost of the EKF per frame against the number of features, on one core: prediction (propagate), the
// predicted measurements with their S, and the update with m measurements, where m = all features or a
// fixed 25; and the full 1-point RANSAC update (hypotheses, low-innovation update, rescue, second update).
// The features are inverse depth (6 parameters each, the larger state) unless the name says xyz.
//   bench_filter --benchmark_out=filter.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/propagation.hpp"
#include "kazeslam/slam/ransac.hpp"
#include "support/filter_world.hpp"

namespace {

using namespace kazeslam::slam;
using kazeslam::test::exact_matches;
using kazeslam::test::FilterWorld;
using kazeslam::test::make_filter_world;

void report(benchmark::State& run, const FilterState& state, std::size_t measurements) {
  run.counters["state_dimension"] = static_cast<double>(state.dimension());
  run.counters["measurements"] = static_cast<double>(measurements);
}

// Predict + one EKF update with m measurements, frame after frame of a converging filter of constant size.
void BM_PredictUpdate(benchmark::State& run, bool xyz, int fixed_measurements) {
  const PinholeCamera camera = kazeslam::test::freiburg1_camera();
  const int features = static_cast<int>(run.range(0));
  FilterWorld world = make_filter_world(features, xyz, camera);
  const std::size_t m = static_cast<std::size_t>(fixed_measurements > 0 ? std::min(fixed_measurements, features) : features);
  std::size_t frame = 0;
  for (auto _ : run) {
    propagate(world.state, 1.0, {});
    const std::vector<Match> matches = exact_matches(world, camera, m, ++frame);
    benchmark::DoNotOptimize(ekf_update(world.state, matches, 1.0));
  }
  report(run, world.state, m);
}

// Predict + the whole 1-point RANSAC update with all features measured.
void BM_PredictRansacUpdate(benchmark::State& run) {
  const PinholeCamera camera = kazeslam::test::freiburg1_camera();
  FilterWorld world = make_filter_world(static_cast<int>(run.range(0)), false, camera);
  std::mt19937_64 random(2);
  std::size_t frame = 0, hypotheses = 0, low_innovation = 0, rescued = 0;
  for (auto _ : run) {
    const RansacOutcome outcome = kazeslam::test::predict_and_ransac_update(world, camera, ++frame, random);
    hypotheses += outcome.hypotheses;
    low_innovation += outcome.low_innovation_inliers.size();
    rescued += outcome.rescued.size();
  }
  report(run, world.state, world.points.size());
  const auto per_frame = [&](std::size_t total) { return static_cast<double>(total) / static_cast<double>(run.iterations()); };
  run.counters["hypotheses"] = per_frame(hypotheses);
  run.counters["low_innovation"] = per_frame(low_innovation);
  run.counters["rescued"] = per_frame(rescued);
}

void feature_counts(benchmark::internal::Benchmark* b) {
  for (const int n : {10, 25, 50, 100, 150, 200}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK_CAPTURE(BM_PredictUpdate, inverse_depth_all_measured, false, 0)->Apply(feature_counts);
BENCHMARK_CAPTURE(BM_PredictUpdate, inverse_depth_25_measured, false, 25)->Apply(feature_counts);
BENCHMARK_CAPTURE(BM_PredictUpdate, xyz_all_measured, true, 0)->Apply(feature_counts);
BENCHMARK(BM_PredictRansacUpdate)->Apply(feature_counts);

}  // namespace

BENCHMARK_MAIN();
