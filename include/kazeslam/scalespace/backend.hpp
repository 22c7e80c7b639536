// The interface every scale-space backend implements: execute a ScaleSpacePlan on one image, expose
// the levels it computed, and list each level's response maxima. Selection across levels and sub-pixel
// refinement are shared by all backends (kazeslam/scalespace/extrema.hpp).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "kazeslam/scalespace/plan.hpp"

namespace kazeslam::scalespace {

// The images one level of the evolution keeps, all of the level's size.
struct LevelImages {
  cv::Mat1f evolved;   // L_i: the nonlinear diffusion at evolution time t_i
  cv::Mat1f smoothed;  // Gaussian (sigma 1) of the image the level's diffusion started from
  cv::Mat1f response;  // scale-normalised Hessian determinant of `smoothed`
};

// A pixel whose response is above the threshold and strictly above its 8 neighbours, with the offset of
// the response's peak (stages::subpixel_offset), which the backend computes as it finds the candidate,
// while the response around it is in cache.
struct Candidate {
  int x = 0;
  int y = 0;
  float response = 0.0f;
  float dx = 0.0f;
  float dy = 0.0f;
};

// Milliseconds spent in each stage of the last computation.
struct StageTimes {
  double contrast = 0;      // contrast factor k
  double smoothing = 0;     // Gaussian of each level and octave halving
  double conductivity = 0;  // Scharr gradients and g(|grad|), where a pass of their own computes them
  double diffusion = 0;     // FED steps (with the conductivities where the FED's sweep computes them: the
                            // cpu backend, the opencl backend on CPU devices)
  double hessian = 0;       // determinant of the Hessian
  double candidates = 0;    // thresholded 3x3 maxima (in the Hessian's sweep, counted there, on the cpu
                            // backend and the opencl backend on CPU devices; what remains is their transfer)
  double selection = 0;     // suppression across levels and sub-pixel refinement
  double total() const {
    return contrast + smoothing + conductivity + diffusion + hessian + candidates + selection;
  }
};

enum class BackendKind {
  Reference,  // the scalar stages of stages.hpp, the ground truth
  Cpu,        // SIMD rows spread over TBB
  OpenCL,     // the kernels of kernels/*.cl on an OpenCL device
  Auto,       // opencl on a GPU when there is one, else cpu (Detector::backend_description says which)
};

std::string_view to_string(BackendKind kind);
// "reference" | "cpu" | "opencl" | "auto"; throws std::invalid_argument otherwise.
BackendKind parse_backend(std::string_view name);

// Where the opencl backend runs.
// How the opencl backend schedules its kernels. Auto: by the kind of device, Bands on CPU devices and
// WholeImage elsewhere. Bands: a work-item per band of rows that runs a level's passes as row wavefronts
// in its core's cache (the cpu backend's scheme). WholeImage: a launch per pass over the whole image, a
// vector per work-item (the GPU's). Both compute the same arithmetic; forcing one serves tests and
// benchmarks.
enum class OpenClSchedule { Auto, Bands, WholeImage };

std::string_view to_string(OpenClSchedule schedule);
// "auto" | "bands" | "images"; throws std::invalid_argument otherwise.
OpenClSchedule parse_opencl_schedule(std::string_view name);

struct OpenClOptions {
  // A device INDEX (platforms in order, then their devices: the order of `clinfo -l`) or a
  // case-insensitive substring of the device or platform name. Empty: $KAZESLAM_OPENCL_DEVICE, and
  // without it the first GPU, else the first device.
  std::string device;
  // Where compiled kernels are cached (empty: $XDG_CACHE_HOME/kazeslam/opencl, else
  // ~/.cache/kazeslam/opencl). A stale or corrupt entry is rebuilt.
  std::filesystem::path program_cache_dir;
  bool cache_programs = true;
  OpenClSchedule schedule = OpenClSchedule::Auto;
  // Pixels per work-item of the row kernels: 4, 8 or 16, or 0 for the device's own (4 on GPUs, the
  // preferred float vector width on CPUs). Setting 4 on a CPU device runs a GPU's kernel configuration
  // there, as the tests do.
  int vector_width = 0;
};

// What a caller can do with the candidates of the finer levels while the coarser ones are computed: a
// backend that finds candidates as it goes calls ready(per_level) once, from any thread, as soon as
// per_level[i] is final for every i < levels, and compute() returns only after ready() has. A backend
// that finds them only at the end never calls it.
struct EarlyCandidates {
  std::size_t levels = 0;
  std::function<void(const std::vector<std::vector<Candidate>>& per_level)> ready;
};

class ScaleSpaceBackend {
 public:
  virtual ~ScaleSpaceBackend() = default;
  virtual BackendKind kind() const = 0;

  // Builds every level of `plan` from `image`, plan.width x plan.height: CV_32FC1 with values in [0, 1],
  // or CV_8UC1, which the backend scales by 1/255 as to_unit_float does (the opencl backend on the
  // device, so that a quarter of the bytes cross to it). Buffers are allocated on the first call for a
  // plan geometry and reused afterwards.
  virtual void compute(const ScaleSpacePlan& plan, const cv::Mat& image, StageTimes& times,
                       const EarlyCandidates& early) = 0;
  void compute(const ScaleSpacePlan& plan, const cv::Mat& image, StageTimes& times) {
    compute(plan, image, times, EarlyCandidates{});
  }

  // The maxima of each level's response inside its border, in raster order.
  virtual void find_candidates(const ScaleSpacePlan& plan, std::vector<std::vector<Candidate>>& per_level,
                               StageTimes& times) const = 0;

  // The images of a level; they hold the last computation until the next compute() (the opencl
  // backend's are views of its mapped device buffers, released by the next compute()). A backend may
  // let the larger levels take turns in a few buffers, so that its working set stays in the cache; then
  // only the last level of each octave keeps its images, unless keep_levels(true) asked for all.
  virtual const LevelImages& level(std::size_t index) const = 0;
  // Every level keeps its images (for inspection and tests; the results are the same either way).
  virtual void keep_levels(bool /*keep*/) {}
  virtual float contrast_factor() const = 0;
  // What runs the computation, for reports: "cpu", "opencl on DEVICE (PLATFORM, GPU)", ...
  virtual std::string description() const { return std::string(to_string(kind())); }
};

// A new backend of that kind (Auto resolved as Detector does). Parallel backends use the TBB arena they
// are called from. Throws std::runtime_error when OpenCL has no platform or device, the selected device
// does not exist, or the kernels do not build.
std::unique_ptr<ScaleSpaceBackend> make_backend(BackendKind kind, const OpenClOptions& opencl = {});

// The SIMD instruction set the cpu backend dispatches to on this CPU ("AVX3", "AVX2", "NEON", ...).
const char* cpu_simd_target();

}  // namespace kazeslam::scalespace
