// The AKAZE keypoint detector: plan + backend + shared keypoint selection, with a thread limit.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <tbb/task_arena.h>

#include "kazeslam/scalespace/backend.hpp"
#include "kazeslam/scalespace/extrema.hpp"
#include "kazeslam/scalespace/keypoint.hpp"
#include "kazeslam/scalespace/options.hpp"
#include "kazeslam/scalespace/plan.hpp"

namespace kazeslam::scalespace {

class Detector {
 public:
  // More threads than any machine this runs on has cores; TBB fails on absurd counts.
  static constexpr int kMaxThreads = 1024;

  // threads: 0 uses every core, in the arena of the thread that calls detect(); N > 0 (at most
  // kMaxThreads), an arena of N threads of the detector's own. The results do not depend on it. `opencl` selects the device of the
  // opencl backend (and of auto). Throws std::runtime_error when the opencl backend cannot start.
  explicit Detector(DetectorOptions options = {}, BackendKind backend = BackendKind::Cpu, int threads = 0,
                    const OpenClOptions& opencl = {});
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  // Detects keypoints in a grey (CV_8U, CV_16U or CV_32F in [0,1]) or BGR image. Keypoints where a
  // non-empty CV_8U `mask` of the image's size is zero are dropped. Throws std::invalid_argument for an
  // empty image, an unsupported type, float values that are not finite or lie outside [0, 1] (naming the
  // value and its pixel) or a mask of the wrong size or type.
  Keypoints detect(const cv::Mat& image, const cv::Mat& mask = cv::Mat());

  const DetectorOptions& options() const { return options_; }
  int threads() const { return threads_; }
  // The plan and backend state of the last detect() call (no plan before the first).
  const ScaleSpacePlan* plan() const { return plan_ ? &*plan_ : nullptr; }
  const ScaleSpaceBackend& backend() const { return *backend_; }
  // Every level keeps its images for backend().level() (ScaleSpaceBackend::keep_levels).
  void keep_levels(bool keep) { backend_->keep_levels(keep); }
  // The backend that runs: never Auto, which resolves to OpenCL or Cpu.
  BackendKind backend_kind() const { return backend_->kind(); }
  // What runs and, for auto, why: "cpu", "opencl on DEVICE (PLATFORM, GPU)",
  // "auto: cpu (no OpenCL GPU: ...)".
  const std::string& backend_description() const { return backend_description_; }
  const StageTimes& last_times() const { return times_; }

 private:
  DetectorOptions options_;
  int threads_;
  std::unique_ptr<ScaleSpaceBackend> backend_;
  std::string backend_description_;
  std::unique_ptr<tbb::task_arena> arena_;  // none with threads = 0
  std::optional<ScaleSpacePlan> plan_;
  cv::Mat1f input_;
  std::vector<std::vector<Candidate>> candidates_;
  KeypointSelector selector_;
  StageTimes times_;
};

// Converts a grey or BGR image of depth 8U, 16U or 32F (in [0, 1]) to single-channel float in [0, 1].
// Throws std::invalid_argument naming the type otherwise, or the first float value that is not finite or
// outside [0, 1] and its pixel.
void to_unit_float(const cv::Mat& image, cv::Mat1f& out);

}  // namespace kazeslam::scalespace
