// Detector throughput: kazeslam's reference, cpu and opencl backends (the opencl one also with each of
// its schedules forced) against OpenCV's AKAZE (on the CPU and through OpenCL), FAST and ORB on the same
// image, at four sizes, in one binary so that ratios come from one run. Each kazeslam benchmark also
// reports its per-stage times (median-free means over the iterations) as counters, in milliseconds; for
// opencl they are the device's kernel times from profiling events. OpenCV's OpenCL path uses a CPU
// device such as PoCL's only when OPENCV_OPENCL_DEVICE=:CPU: is set before the program starts; otherwise
// its cv::UMat runs on the CPU path, which the label says. Built as bench_detect_synthetic
// (KAZESLAM_BENCH_SYNTHETIC_IMAGE), it always times the synthetic image and needs no opencv_imgcodecs,
// whose libraries are too many to carry to a GPU machine (tools/device/).
//   bench_detect --benchmark_out=bench.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/core/ocl.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#ifndef KAZESLAM_BENCH_SYNTHETIC_IMAGE
#include <opencv2/imgcodecs.hpp>
#endif
#include <opencv2/imgproc.hpp>

#include "kazeslam/scalespace/detector.hpp"

namespace {

using kazeslam::scalespace::BackendKind;
using kazeslam::scalespace::OpenClOptions;
using kazeslam::scalespace::OpenClSchedule;

struct Size {
  int width;
  int height;
};
constexpr Size kSizes[] = {{320, 240}, {640, 480}, {1280, 720}, {1920, 1080}};

// What the benchmarks detect in: graf1.png from opencv-doc, or, when it cannot be read (or in
// bench_detect_synthetic), noise blurred at several scales (keypoints at every size of the benchmark).
// The run's context names which (main()), since the two give other times.
struct SourceImage {
  cv::Mat grey;
  std::string name;  // the file, or what stands in for it
};

const SourceImage& source_image() {
  static const SourceImage source = [] {
    cv::Mat grey;
#ifndef KAZESLAM_BENCH_SYNTHETIC_IMAGE
    const std::string path = std::string(KAZESLAM_OPENCV_SAMPLES_DIR) + "/graf1.png";
    grey = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (!grey.empty()) return SourceImage{grey, path};
    std::cerr << "bench_detect: " << path << " cannot be read: timing noise blurred at three scales instead\n";
#endif
    // Noise blurred at three scales and summed, contrast stretched: structure at every octave.
    cv::Mat1f sum(480, 640, 0.0f);
    cv::RNG random(1);
    for (const double sigma : {2.0, 6.0, 18.0}) {
      cv::Mat1f noise(sum.size());
      random.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
      cv::GaussianBlur(noise, noise, cv::Size(0, 0), sigma);
      cv::normalize(noise, noise, 0.0, 1.0, cv::NORM_MINMAX);
      sum += noise;
    }
    cv::normalize(sum, sum, 0.0, 255.0, cv::NORM_MINMAX);
    sum.convertTo(grey, CV_8U);
    return SourceImage{grey, "synthetic (noise blurred at three scales, 640x480, seed 1)"};
  }();
  return source;
}

// The source image resized (area) to the size.
const cv::Mat& image_of_size(int width, int height) {
  static std::map<std::pair<int, int>, cv::Mat> cache;
  cv::Mat& image = cache[{width, height}];
  if (image.empty()) {
    const cv::Mat& grey = source_image().grey;
    cv::resize(grey, image, cv::Size(width, height), 0, 0, grey.cols > width ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  return image;
}

// The label: the image size, then `device` where the benchmark says what it ran on.
void set_size_label(benchmark::State& state, const cv::Mat& image, std::size_t keypoints,
                    const std::string& device = "") {
  state.counters["keypoints"] = static_cast<double>(keypoints);
  state.counters["pixels"] = static_cast<double>(image.total());
  state.SetLabel(std::to_string(image.cols) + "x" + std::to_string(image.rows) + (device.empty() ? "" : " ") + device);
}

void BM_Kazeslam(benchmark::State& state, BackendKind backend, int threads,
                 const OpenClOptions& opencl = {}) {
  const cv::Mat& image = image_of_size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::optional<kazeslam::scalespace::Detector> started;
  try {
    started.emplace(kazeslam::scalespace::DetectorOptions{}, backend, threads, opencl);
  } catch (const std::runtime_error& e) {  // no OpenCL platform or device
    state.SkipWithError(e.what());
    return;
  }
  kazeslam::scalespace::Detector& detector = *started;
  std::size_t keypoints = detector.detect(image).size();
  kazeslam::scalespace::StageTimes sum;
  for (auto _ : state) {
    keypoints = detector.detect(image).size();
    const auto& t = detector.last_times();
    sum.contrast += t.contrast;
    sum.smoothing += t.smoothing;
    sum.conductivity += t.conductivity;
    sum.diffusion += t.diffusion;
    sum.hessian += t.hessian;
    sum.candidates += t.candidates;
    sum.selection += t.selection;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["contrast_ms"] = sum.contrast / n;
  state.counters["smoothing_ms"] = sum.smoothing / n;
  state.counters["conductivity_ms"] = sum.conductivity / n;
  state.counters["diffusion_ms"] = sum.diffusion / n;
  state.counters["hessian_ms"] = sum.hessian / n;
  state.counters["candidates_ms"] = sum.candidates / n;
  state.counters["selection_ms"] = sum.selection / n;
  set_size_label(state, image, keypoints, backend == BackendKind::OpenCL ? detector.backend_description() : "");
}

// OpenCV runs its parallel loops on its own pool; setNumThreads bounds it for the benchmark's duration.
void BM_OpenCv(benchmark::State& state, const cv::Ptr<cv::Feature2D>& detector, int threads) {
  const cv::Mat& image = image_of_size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const int previous = cv::getNumThreads();
  cv::setNumThreads(threads);
  std::vector<cv::KeyPoint> keypoints;
  detector->detect(image, keypoints);
  for (auto _ : state) {
    detector->detect(image, keypoints);
    benchmark::DoNotOptimize(keypoints.data());
  }
  cv::setNumThreads(previous);
  set_size_label(state, image, keypoints.size());
}

// OpenCV's AKAZE on a cv::UMat with OpenCL enabled: its OpenCL kernels where OpenCV found a device.
void BM_OpenCvOpenCl(benchmark::State& state) {
  const cv::Mat& image = image_of_size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cv::ocl::setUseOpenCL(true);
  const std::string device = cv::ocl::useOpenCL() ? "OpenCL device " + cv::ocl::Device::getDefault().name()
                                                  : std::string("no OpenCL device: the CPU path");
  const cv::UMat input = image.getUMat(cv::ACCESS_READ);
  const cv::Ptr<cv::Feature2D> detector = cv::AKAZE::create();
  std::vector<cv::KeyPoint> keypoints;
  detector->detect(input, keypoints);
  for (auto _ : state) {
    detector->detect(input, keypoints);
    benchmark::DoNotOptimize(keypoints.data());
  }
  set_size_label(state, image, keypoints.size(), device);
}

void register_all() {
  const auto add = [](const std::string& name, auto function) {
    auto* b = benchmark::RegisterBenchmark(name.c_str(), function);
    for (const Size& s : kSizes) b->Args({s.width, s.height});
    b->Unit(benchmark::kMillisecond)->UseRealTime();
    return b;
  };
  add("reference", [](benchmark::State& s) { BM_Kazeslam(s, BackendKind::Reference, 1); })->Iterations(2);
  for (int threads : {1, 2}) {
    const std::string suffix = "/threads:" + std::to_string(threads);
    add("cpu" + suffix, [threads](benchmark::State& s) { BM_Kazeslam(s, BackendKind::Cpu, threads); });
    add("opencv_akaze" + suffix, [threads](benchmark::State& s) { BM_OpenCv(s, cv::AKAZE::create(), threads); });
  }
  // The device (PoCL: all cores) runs the scale space; the keypoint selection uses every core as well.
  add("opencl", [](benchmark::State& s) { BM_Kazeslam(s, BackendKind::OpenCL, 0); });
  // Each schedule forced, whichever the device would take (bands on CPU devices, images on GPUs).
  for (const OpenClSchedule schedule : {OpenClSchedule::Bands, OpenClSchedule::WholeImage}) {
    OpenClOptions opencl;
    opencl.schedule = schedule;
    add("opencl/schedule:" + std::string(to_string(schedule)),
        [opencl](benchmark::State& s) { BM_Kazeslam(s, BackendKind::OpenCL, 0, opencl); });
  }
  add("opencv_akaze_opencl", BM_OpenCvOpenCl);
  add("opencv_fast", [](benchmark::State& s) { BM_OpenCv(s, cv::FastFeatureDetector::create(), 1); });
  add("opencv_orb", [](benchmark::State& s) { BM_OpenCv(s, cv::ORB::create(), 1); });
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::AddCustomContext("image", source_image().name);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
