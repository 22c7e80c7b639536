#include "kazeslam/scalespace/detector.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "kazeslam/scalespace/extrema.hpp"
#include "scalespace/backends.hpp"
#include "scalespace/cpu_kernels.hpp"
#include "scalespace/stopwatch.hpp"

namespace kazeslam::scalespace {

std::string_view to_string(BackendKind kind) {
  switch (kind) {
    case BackendKind::Reference: return "reference";
    case BackendKind::Cpu: return "cpu";
    case BackendKind::OpenCL: return "opencl";
    case BackendKind::Auto: return "auto";
  }
  return "unknown";
}

BackendKind parse_backend(std::string_view name) {
  for (BackendKind kind : {BackendKind::Reference, BackendKind::Cpu, BackendKind::OpenCL, BackendKind::Auto}) {
    if (name == to_string(kind)) return kind;
  }
  throw std::invalid_argument("unknown backend '" + std::string(name) +
                              "' (expected reference, cpu, opencl or auto)");
}

std::string_view to_string(OpenClSchedule schedule) {
  switch (schedule) {
    case OpenClSchedule::Auto: return "auto";
    case OpenClSchedule::Bands: return "bands";
    case OpenClSchedule::WholeImage: return "images";
  }
  return "unknown";
}

OpenClSchedule parse_opencl_schedule(std::string_view name) {
  for (OpenClSchedule schedule : {OpenClSchedule::Auto, OpenClSchedule::Bands, OpenClSchedule::WholeImage}) {
    if (name == to_string(schedule)) return schedule;
  }
  throw std::invalid_argument("unknown OpenCL schedule '" + std::string(name) + "' (expected auto, bands or images)");
}

std::unique_ptr<ScaleSpaceBackend> make_backend(BackendKind kind, const OpenClOptions& opencl) {
  switch (kind) {
    case BackendKind::Reference: return make_reference_backend();
    case BackendKind::Cpu: return make_cpu_backend();
    case BackendKind::OpenCL: return make_opencl_backend(opencl);
    case BackendKind::Auto: return choose_auto_backend(opencl).backend;
  }
  throw std::invalid_argument("unknown backend kind");
}

const char* cpu_simd_target() { return cpu::simd_target(); }

namespace {

// A float image's values must lie in [0, 1], as 8- and 16-bit images are scaled to: the threshold and the
// contrast factor are calibrated on that range, a float image of 8-bit values would give thousands of
// keypoints of noise without a word, and values near the largest float overflow the derivatives to
// infinities (the fuzz target found the cpu backend's histogram indexing past its end with them).
void require_unit_range(const cv::Mat& image) {
  const cv::Mat values = image.reshape(1);
  // One pass for the images that pass. checkRange takes [min, max) and compares floats by their bits, so
  // max is the float after 1, and -0 (below +0 by its bits) fails here and passes the exact checks below,
  // which also say what failed.
  if (cv::checkRange(values, true, nullptr, 0.0, std::nextafter(1.0f, 2.0f))) return;
  cv::Point at;
  if (!cv::checkRange(values, true, &at)) {
    throw std::invalid_argument("the float image contains NaN or infinite values (the first at pixel (" +
                                std::to_string(at.x / image.channels()) + ", " + std::to_string(at.y) + "))");
  }
  double low = 0.0, high = 0.0;
  cv::Point low_at, high_at;
  cv::minMaxLoc(values, &low, &high, &low_at, &high_at);
  if (low < 0.0 || high > 1.0) {
    const bool below = low < 0.0;
    const cv::Point& where = below ? low_at : high_at;
    std::ostringstream message;
    message << "the float image has values outside [0, 1]: " << (below ? low : high) << " at pixel ("
            << where.x / image.channels() << ", " << where.y << ") (scale it to [0, 1], by 1/255 for 8-bit values)";
    throw std::invalid_argument(message.str());
  }
}

}  // namespace

void to_unit_float(const cv::Mat& image, cv::Mat1f& out) {
  if (image.empty()) throw std::invalid_argument("the image is empty");
  const int channels = image.channels();
  if (channels != 1 && channels != 3 && channels != 4) {
    throw std::invalid_argument("unsupported image with " + std::to_string(channels) +
                                " channels (expected grey, BGR or BGRA)");
  }
  double scale = 1.0;
  switch (image.depth()) {
    case CV_8U: scale = 1.0 / 255.0; break;
    case CV_16U: scale = 1.0 / 65535.0; break;
    case CV_32F: break;
    default:
      throw std::invalid_argument("unsupported image depth " + std::to_string(image.depth()) +
                                  " (expected CV_8U, CV_16U or CV_32F)");
  }
  if (image.depth() == CV_32F) require_unit_range(image);
  cv::Mat grey = image;
  if (channels == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  if (channels == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  grey.convertTo(out, CV_32F, scale);
}

void check_backend_input(const ScaleSpacePlan& plan, const cv::Mat& image) {
  if (image.type() != CV_32FC1 && image.type() != CV_8UC1) {
    throw std::invalid_argument("a scale-space backend takes CV_32FC1 or CV_8UC1 images, not type " +
                                std::to_string(image.type()));
  }
  if (image.cols != plan.width || image.rows != plan.height) {
    throw std::invalid_argument("the image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                ", the plan's " + std::to_string(plan.width) + "x" + std::to_string(plan.height));
  }
}

cv::Mat1f unit_float_input(const ScaleSpacePlan& plan, const cv::Mat& image, cv::Mat1f& scratch) {
  check_backend_input(plan, image);
  if (image.type() == CV_32FC1) return image;
  to_unit_float(image, scratch);
  return scratch;
}

Detector::Detector(DetectorOptions options, BackendKind backend, int threads, const OpenClOptions& opencl)
    : options_(options), threads_(threads) {
  options_.validate();
  if (threads < 0 || threads > kMaxThreads) {
    throw std::invalid_argument("threads = " + std::to_string(threads) + " (expected 0 to " +
                                std::to_string(kMaxThreads) + ")");
  }
  if (backend == BackendKind::Auto) {
    BackendChoice choice = choose_auto_backend(opencl);
    backend_ = std::move(choice.backend);
    backend_description_ = std::move(choice.description);
  } else {
    backend_ = make_backend(backend, opencl);
    backend_description_ = backend_->description();
  }
  // With every core the detection runs in the caller's arena, so that a caller which runs it as a task
  // beside other work can help it from that arena when its own work is done (pipeline::run_tracking).
  if (threads > 0) arena_ = std::make_unique<tbb::task_arena>(threads);
}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

Keypoints Detector::detect(const cv::Mat& image, const cv::Mat& mask) {
  // A grey 8-bit frame goes to the backend as it is, which converts it (the opencl backend on its device);
  // any other is converted here.
  const bool grey_bytes = !image.empty() && image.type() == CV_8UC1;
  if (!grey_bytes) to_unit_float(image, input_);
  const cv::Mat& input = grey_bytes ? image : input_;
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != image.size())) {
    throw std::invalid_argument("the mask must be CV_8UC1 of the image's size " + std::to_string(image.cols) +
                                "x" + std::to_string(image.rows));
  }
  if (!plan_ || plan_->width != input.cols || plan_->height != input.rows) {
    plan_ = make_plan(options_, input.cols, input.rows);
  }
  times_ = {};
  Keypoints keypoints;
  const auto work = [&] {
    // The selection of the finer levels overlaps the computation of the last octave where the backend
    // allows; select() does the rest, or all of it.
    double early_ms = 0.0;
    const EarlyCandidates early{KeypointSelector::early_levels(*plan_), [&](const auto& per_level) {
                                  Stopwatch clock;
                                  selector_.select_early(*plan_, per_level);
                                  early_ms = clock.lap_ms();
                                }};
    try {
      backend_->compute(*plan_, input, times_, early);
      backend_->find_candidates(*plan_, candidates_, times_);
    } catch (...) {
      selector_.abandon();
      throw;
    }
    times_.selection += early_ms;
    Stopwatch clock;
    keypoints = selector_.select(*plan_, candidates_);
    if (!mask.empty()) {
      std::erase_if(keypoints, [&](const Keypoint& kp) {
        const int x = std::clamp(static_cast<int>(std::lround(kp.x)), 0, mask.cols - 1);
        const int y = std::clamp(static_cast<int>(std::lround(kp.y)), 0, mask.rows - 1);
        return mask.at<uchar>(y, x) == 0;
      });
    }
    keep_strongest(keypoints, static_cast<std::size_t>(options_.max_keypoints));
    times_.selection += clock.lap_ms();
  };
  if (arena_) {
    arena_->execute(work);
  } else {
    work();
  }
  return keypoints;
}

}  // namespace kazeslam::scalespace
