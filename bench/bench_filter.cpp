// Cost of the EKF per frame against the number of features, on one core: prediction (propagate), the
// predicted measurements with their S, and the update with m measurements, where m = all features or a
// fixed 25; and the full 1-point RANSAC update (hypotheses, low-innovation update, rescue, second update).
// The features are inverse depth (6 parameters each, the larger state) unless the name says xyz. And the
// patch matching of one feature: the warped template's prediction and its ZNCC search over the gate, for
// a gate of 3 px standard deviation (30 Hz tracking) and of 12 px (15 Hz, the matching cliff of
// docs/performance.md).
//   bench_filter --benchmark_out=filter.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "kazeslam/slam/allocator.hpp"
#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/patches.hpp"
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

// One feature's template prediction and search in a textured 640x480 image, the camera at the pose that
// stored the patch (so the best match is the stored position), with S = sigma^2 I.
void BM_MatchFeature(benchmark::State& run) {
  const PinholeCamera camera = kazeslam::test::freiburg1_camera();
  cv::Mat1b image(480, 640);
  cv::randu(image, 0, 256);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.5);
  const Eigen::Vector2d pixel(320.3, 240.6);
  const CameraPose pose;
  const Eigen::Vector3d ray = *camera.back_project(pixel);
  const StoredPatch patch = store_patch(image, pixel, pose, -ray.normalized(), 41);
  const Eigen::Vector4d point(ray.x(), ray.y(), ray.z(), 0.5);  // inverse depth 0.5: 2 m along the ray
  const double sigma = static_cast<double>(run.range(0));
  const Eigen::Matrix2d s = Eigen::Matrix2d::Identity() * sigma * sigma;
  std::size_t found = 0;
  for (auto _ : run) {
    const std::optional<cv::Mat1f> templ = predict_template(patch, point, pose, pixel, camera, 13);
    if (templ && search_template(image, *templ, pixel, s, kChiSquare95TwoDof, 0.8)) ++found;
  }
  run.counters["found"] = static_cast<double>(found) / static_cast<double>(run.iterations());
}
BENCHMARK(BM_MatchFeature)->Arg(3)->Arg(12)->Unit(benchmark::kMicrosecond);

void feature_counts(benchmark::internal::Benchmark* b) {
  for (const int n : {10, 25, 50, 100, 150, 200}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK_CAPTURE(BM_PredictUpdate, inverse_depth_all_measured, false, 0)->Apply(feature_counts);
BENCHMARK_CAPTURE(BM_PredictUpdate, inverse_depth_25_measured, false, 25)->Apply(feature_counts);
BENCHMARK_CAPTURE(BM_PredictUpdate, xyz_all_measured, true, 0)->Apply(feature_counts);
BENCHMARK(BM_PredictRansacUpdate)->Apply(feature_counts);

}  // namespace

int main(int argc, char** argv) {
  kazeslam::slam::keep_freed_memory_in_process();  // as the kazeslam program runs the filter
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
