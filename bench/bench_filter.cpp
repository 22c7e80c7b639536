// Cost of the EKF per frame against the number of features, on one core: prediction (propagate), the
// predicted measurements with their S, and the update with m measurements, where m = all features or a
// fixed 25; and the full 1-point RANSAC update (hypotheses, low-innovation update, rescue, second update).
// The features are inverse depth (6 parameters each, the larger state) unless the name says xyz.
//   bench_filter --benchmark_out=filter.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "kazeslam/slam/feature_init.hpp"
#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/propagation.hpp"
#include "kazeslam/slam/ransac.hpp"

namespace {

using namespace kazeslam::slam;

// The TUM freiburg1 camera.
PinholeCamera freiburg1() { return PinholeCamera(intrinsics_of(kazeslam::io::calibration_preset("fr1"))); }

// Points 2 to 6 m in front of a camera at the origin, each the start of an inverse-depth feature (so the
// covariance is correlated with the camera as in a real run); `xyz` converts them all to points.
struct World {
  FilterState state;
  std::vector<Eigen::Vector3d> points;
};

World make_world(int features, bool xyz, const PinholeCamera& camera) {
  World world;
  world.state.covariance().diagonal().segment<6>(camera_block::velocity).setConstant(0.025 * 0.025);
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> u(30.0, 610.0), v(30.0, 450.0), depth(2.0, 6.0);
  for (int i = 0; i < features; ++i) {
    const Eigen::Vector2d pixel(u(random), v(random));
    add_inverse_depth_feature(world.state, pixel, camera, {}, 1.0, 0);
    world.points.push_back(*camera.back_project(pixel) * depth(random));
  }
  if (xyz) {
    std::vector<FeatureId> ids;
    for (const FeatureSlot& slot : world.state.features()) ids.push_back(slot.id);
    for (const FeatureId id : ids) convert_to_xyz(world.state, id);
  }
  return world;
}

// The first `count` features measured at the exact projections of their points from the true camera of
// frame k, which sways a few centimetres sideways (so every point stays in view however long the run).
std::vector<Match> measure(const World& world, const PinholeCamera& camera, std::size_t count, std::size_t k) {
  const double t = static_cast<double>(k);
  const Eigen::Vector3d position(0.05 * std::sin(0.1 * t), 0.02 * std::sin(0.07 * t), 0.0);
  std::vector<Match> matches;
  for (std::size_t i = 0; i < world.points.size() && matches.size() < count; ++i) {
    const auto prediction = predict_measurement(world.state, world.state.features()[i], camera, 1.0);
    const auto pixel = camera.project(world.points[i] - position);
    if (prediction && pixel) matches.push_back({*prediction, *pixel});
  }
  return matches;
}

void report(benchmark::State& run, const FilterState& state, std::size_t measurements) {
  run.counters["state_dimension"] = static_cast<double>(state.dimension());
  run.counters["measurements"] = static_cast<double>(measurements);
}

// Predict + one EKF update with m measurements, frame after frame of a converging filter of constant size.
void BM_PredictUpdate(benchmark::State& run, bool xyz, int fixed_measurements) {
  const PinholeCamera camera = freiburg1();
  const int features = static_cast<int>(run.range(0));
  World world = make_world(features, xyz, camera);
  const std::size_t m = static_cast<std::size_t>(fixed_measurements > 0 ? std::min(fixed_measurements, features) : features);
  std::size_t frame = 0;
  for (auto _ : run) {
    propagate(world.state, 1.0, {});
    const std::vector<Match> matches = measure(world, camera, m, ++frame);
    benchmark::DoNotOptimize(ekf_update(world.state, matches, 1.0));
  }
  report(run, world.state, m);
}

// Predict + the whole 1-point RANSAC update with all features measured.
void BM_PredictRansacUpdate(benchmark::State& run) {
  const PinholeCamera camera = freiburg1();
  World world = make_world(static_cast<int>(run.range(0)), false, camera);
  std::mt19937_64 random(2);
  std::size_t frame = 0, hypotheses = 0, low_innovation = 0, rescued = 0;
  for (auto _ : run) {
    propagate(world.state, 1.0, {});
    const std::vector<Match> matches = measure(world, camera, world.points.size(), ++frame);
    const RansacOutcome outcome = one_point_ransac_update(world.state, matches, camera, 1.0, {}, random);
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
