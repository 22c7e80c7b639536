// The opencl backend: the plan executed by the kernels of kernels/*.cl on one OpenCL device, through two
// in-order queues per backend: one smooths and diffuses the levels in turn, the other computes each
// level's response and candidates once its smoothed image exists. The schedule (OpenClSchedule) is a
// work-item per band of rows on CPU devices, a launch per pass over the whole image on GPUs; both
// compute the same arithmetic. Every stage runs on the device with no host round trip in between: the
// input goes up once, and after the last level one synchronisation brings back the contrast factor and
// the candidate counts, then a second one the candidates of each level with their responses and
// sub-pixel offsets (only they; the host sorts them into raster order). The level images stay on the
// device until level(i) asks for them.
//
// Images reach the host by mapping their buffers, not by copying them: on a device that shares the
// host's memory (PoCL, integrated GPUs) a map is free, elsewhere it is the transfer a read would be.
// They stay mapped until the next compute(), which unmaps them before its kernels write.
//
// Stage times are the durations of the device commands from profiling events (commands of the two
// queues may overlap); the upload counts as smoothing, the transfers and the host sort as candidates.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kazeslam/scalespace/stages.hpp"
#include "kernels/band_scratch.h"
#include "scalespace/backends.hpp"
#include "scalespace/band_count.hpp"
#include "scalespace/opencl_context.hpp"
#include "scalespace/stopwatch.hpp"

namespace kazeslam::scalespace {

namespace {

using opencl::check;

static_assert(sizeof(Candidate) == 5 * sizeof(cl_int), "find_candidates writes Candidate as five 32-bit words");

std::size_t round_up(std::size_t n, std::size_t multiple) { return (n + multiple - 1) / multiple * multiple; }

// The layout of a device image (layout_t of kernels/common.cl): rows of `pitch` floats, pixel (0, 0) at
// offset `margin`, margins of that width before and after each row, which hold the border for kernels
// that read across it, and one more vector after the row for the last vector's lanes beyond the width.
// The margin is a multiple of the vector width and the pitch of 16 floats, so that vectors start aligned.
struct ImageLayout {
  int width = 0;
  int height = 0;
  int pitch = 0;
  int margin = 0;

  ImageLayout() = default;
  // reach: the farthest any kernel's horizontal taps read beyond a row.
  ImageLayout(int w, int h, int reach, int vector_width)
      : width(w), height(h), margin(static_cast<int>(round_up(static_cast<std::size_t>(std::max(reach, 1)),
                                                             static_cast<std::size_t>(vector_width)))) {
    pitch = static_cast<int>(round_up(static_cast<std::size_t>(2 * margin + w + vector_width), 16));
  }
  cl_int4 arg() const { return {{width, height, pitch, margin}}; }
  std::size_t bytes() const {
    return sizeof(float) * static_cast<std::size_t>(pitch) * static_cast<std::size_t>(height);
  }
};

// Border rules of kernels/common.cl.
constexpr cl_int kBorderReplicate = 0;
constexpr cl_int kBorderReflect101 = 1;

cl_int diffusivity_code(Diffusivity diffusivity) {  // the DIFFUSIVITY_* values of kernels/diffusion.cl
  switch (diffusivity) {
    case Diffusivity::PeronaMalikG1: return 0;
    case Diffusivity::PeronaMalikG2: return 1;
    case Diffusivity::Weickert: return 2;
    case Diffusivity::Charbonnier: return 3;
  }
  throw std::invalid_argument("unknown diffusivity");
}

// Per-column partial histograms of the contrast factor take at most this much device memory; more bins
// make each partial cover several columns.
constexpr std::size_t kHistogramBudgetBytes = std::size_t{8} << 20;

std::string kernel_name(cl_kernel kernel) {
  char name[128] = {};
  clGetKernelInfo(kernel, CL_KERNEL_FUNCTION_NAME, sizeof(name) - 1, name, nullptr);
  return name;
}

// Checks a call on a kernel, naming the kernel only when it failed.
void check_kernel_call(cl_int status, const char* call, cl_kernel kernel) {
  if (status != CL_SUCCESS) check(status, std::string(call) + "(" + kernel_name(kernel) + ")");
}

// A __local argument of this many bytes.
struct LocalBytes {
  std::size_t bytes;
};

void set_arg(cl_kernel kernel, cl_uint index, LocalBytes local) {
  check_kernel_call(clSetKernelArg(kernel, index, local.bytes, nullptr), "clSetKernelArg", kernel);
}

void set_arg(cl_kernel kernel, cl_uint index, const opencl::Buffer& buffer) {
  const cl_mem mem = buffer.get();
  check_kernel_call(clSetKernelArg(kernel, index, sizeof(mem), &mem), "clSetKernelArg", kernel);
}

template <class T>
void set_arg(cl_kernel kernel, cl_uint index, const T& value) {
  check_kernel_call(clSetKernelArg(kernel, index, sizeof(T), &value), "clSetKernelArg", kernel);
}

template <class... Args>
cl_kernel with_args(const opencl::Kernel& kernel, const Args&... args) {
  cl_uint index = 0;
  (set_arg(kernel.get(), index++, args), ...);
  return kernel.get();
}

// The buffers and tables of a backend depend on these parts of the plan only; the rest (threshold,
// diffusivity, percentile) is passed at each launch.
bool same_buffers(const ScaleSpacePlan& a, const ScaleSpacePlan& b) {
  if (a.width != b.width || a.height != b.height || a.level_count() != b.level_count() ||
      a.base_kernel_size != b.base_kernel_size || a.options.sigma0 != b.options.sigma0 ||
      a.options.contrast_bins != b.options.contrast_bins) {
    return false;
  }
  for (std::size_t i = 0; i < a.level_count(); ++i) {
    const LevelGeometry& x = a.levels[i];
    const LevelGeometry& y = b.levels[i];
    if (x.width != y.width || x.height != y.height || x.derivative_radius != y.derivative_radius ||
        x.border != y.border) {
      return false;
    }
  }
  return a.fed_steps == b.fed_steps;
}

class OpenClBackend final : public ScaleSpaceBackend {
 public:
  explicit OpenClBackend(const OpenClOptions& options)
      : device_(opencl::DeviceContext::acquire(options)), kernels_(device_->program()) {
    for (opencl::Queue* queue : {&queue_, &response_queue_}) {
      cl_int status = CL_SUCCESS;
      *queue = opencl::Queue(
          clCreateCommandQueue(device_->context(), device_->device().id, CL_QUEUE_PROFILING_ENABLE, &status));
      check(status, "clCreateCommandQueue(" + device_->device().describe() + ")");
    }
    active_queue_ = queue_.get();
    // Work-groups of 8 rows of 128 pixels (32 x 8 work-items of float4 on a GPU, the common choice there;
    // on PoCL the fastest measured), fewer rows where a device allows fewer work-items.
    vector_width_ = device_->vector_width();
    row_group_width_ = kRowGroupPixels / static_cast<std::size_t>(vector_width_);
    group_height_ = std::clamp<std::size_t>(device_->device().max_work_group_size / kGroupWidth, 1, 8);
    in_bands_ = options.schedule == OpenClSchedule::Bands ||
                (options.schedule == OpenClSchedule::Auto && !device_->device().is_gpu());
    if (!in_bands_) choose_fed_tiles();
  }

  ~OpenClBackend() override {
    if (response_queue_) clFinish(response_queue_.get());
    if (!queue_) return;
    for (const Mapping& m : mappings_) clEnqueueUnmapMemObject(queue_.get(), m.buffer, m.pointer, 0, nullptr, nullptr);
    clFinish(queue_.get());  // pending transfers write into host memory owned by this object
  }

  OpenClBackend(const OpenClBackend&) = delete;
  OpenClBackend& operator=(const OpenClBackend&) = delete;

  BackendKind kind() const override { return BackendKind::OpenCL; }
  std::string description() const override {
    return "opencl on " + device_->device().describe() + (in_bands_ ? ", bands of rows" : ", whole-image passes");
  }

  using ScaleSpaceBackend::compute;
  // Finds the candidates only after all levels: never calls early.ready.
  void compute(const ScaleSpacePlan& plan, const cv::Mat& image, StageTimes& times,
               const EarlyCandidates& /*early*/) override {
    unmap_all();
    prepare(plan);
    events_.clear();
    check_backend_input(plan, image);
    try {
      enqueue_computation(plan, image);
      check(clFinish(queue_.get()), "clFinish");
      check(clFinish(response_queue_.get()), "clFinish(responses)");
      add_event_times(times);
    } catch (...) {
      active_queue_ = queue_.get();
      clFinish(queue_.get());
      clFinish(response_queue_.get());
      events_.clear();
      counts_.assign(plan.level_count(), 0);
      throw;
    }
  }

  void find_candidates(const ScaleSpacePlan& plan, std::vector<std::vector<Candidate>>& per_level,
                       StageTimes& times) const override {
    Stopwatch clock;
    per_level.resize(plan.level_count());
    for (std::size_t i = 0; i < plan.level_count(); ++i) {
      const cl_uint count = counts_.at(i);
      if (count > device_levels_[i].candidate_capacity) {
        // Strict 3x3 maxima are never adjacent, which the capacity accounts for.
        throw std::logic_error("more candidates than a level can hold");
      }
      per_level[i].resize(count);
      if (count == 0) continue;
      const std::size_t offset = sizeof(Candidate) * device_levels_[i].candidate_first;
      check(clEnqueueReadBuffer(queue_.get(), candidates_.get(), CL_FALSE, offset, sizeof(Candidate) * count,
                                per_level[i].data(), 0, nullptr, nullptr),
            "clEnqueueReadBuffer(candidates)");
    }
    check(clFinish(queue_.get()), "clFinish");
    for (std::vector<Candidate>& candidates : per_level) {
      std::sort(candidates.begin(), candidates.end(),
                [](const Candidate& a, const Candidate& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
    }
    times.candidates += clock.lap_ms();
  }

  // The first call after a computation brings every level's images to the host in one synchronisation
  // (whoever asks for one level, a test or an inspection, asks for all of them).
  const LevelImages& level(std::size_t index) const override {
    const LevelImages& images = levels_.at(index);
    if (!images_on_host_.load(std::memory_order_acquire)) {
      const std::lock_guard lock(download_mutex_);
      if (!images_on_host_.load(std::memory_order_relaxed)) {
        for (std::size_t i = 0; i < levels_.size(); ++i) {
          const DeviceLevel& d = device_levels_[i];
          levels_[i].smoothed = map_image(d.smoothed, d.layout, CL_FALSE, nullptr);
          levels_[i].evolved = i == 0 ? levels_[i].smoothed : map_image(d.evolved, d.layout, CL_FALSE, nullptr);
          levels_[i].response = map_image(d.response, d.layout, CL_FALSE, nullptr);
        }
        check(clFinish(queue_.get()), "clFinish");
        images_on_host_.store(true, std::memory_order_release);
      }
    }
    return images;
  }

  float contrast_factor() const override { return contrast_; }

 private:
  static constexpr std::size_t kGroupWidth = 32;
  static constexpr std::size_t kRowGroupPixels = 128;
  // Levels that one work-group covers in at most this many sweeps run all their FED steps in one launch.
  // (32 puts the two deepest octaves of a 640x480 image there: 8 launches instead of 134.)
  static constexpr std::size_t kOneGroupFedSweeps = 32;
  static constexpr std::size_t kGroupItems1d = 64;
  // fed_steps_in_tiles: a tile is this many vectors wide (64 pixels of float4 on a GPU).
  static constexpr std::size_t kFedTileVectors = 16;
  static constexpr std::size_t kBandsPerComputeUnit = 4;

  struct Kernels {
    explicit Kernels(cl_program program)
        : unit_from_bytes(make(program, "unit_from_bytes")),
          extend_rows(make(program, "extend_rows")),
          gaussian_columns(make(program, "gaussian_columns")),
          gaussian_rows(make(program, "gaussian_rows")),
          area_halve(make(program, "area_halve")),
          area_resize(make(program, "area_resize")),
          gradient_magnitude(make(program, "gradient_magnitude")),
          column_maxima(make(program, "column_maxima")),
          reduce_maxima(make(program, "reduce_maxima")),
          magnitude_histogram(make(program, "magnitude_histogram")),
          reduce_histogram(make(program, "reduce_histogram")),
          contrast_from_histogram(make(program, "contrast_from_histogram")),
          conductivity(make(program, "conductivity")),
          fed_steps_in_tiles(make(program, "fed_steps_in_tiles")),
          fed_steps_in_one_group(make(program, "fed_steps_in_one_group")),
          smooth_and_diffuse_in_bands(make(program, "smooth_and_diffuse_in_bands")),
          gaussian_in_bands(make(program, "gaussian_in_bands")),
          hessian_in_bands(make(program, "hessian_in_bands")),
          gradient_magnitude_in_bands(make(program, "gradient_magnitude_in_bands")),
          magnitude_histogram_in_bands(make(program, "magnitude_histogram_in_bands")),
          hessian_vertical(make(program, "hessian_vertical")),
          hessian_determinant(make(program, "hessian_determinant")),
          find_candidates(make(program, "find_candidates")) {}

    static opencl::Kernel make(cl_program program, const char* name) {
      cl_int status = CL_SUCCESS;
      opencl::Kernel kernel(clCreateKernel(program, name, &status));
      check(status, std::string("clCreateKernel(") + name + ")");
      return kernel;
    }

    opencl::Kernel unit_from_bytes, extend_rows, gaussian_columns, gaussian_rows, area_halve, area_resize,
        gradient_magnitude, column_maxima, reduce_maxima, magnitude_histogram, reduce_histogram,
        contrast_from_histogram, conductivity, fed_steps_in_tiles, fed_steps_in_one_group, smooth_and_diffuse_in_bands,
        gaussian_in_bands, hessian_in_bands, gradient_magnitude_in_bands, magnitude_histogram_in_bands,
        hessian_vertical, hessian_determinant, find_candidates;
  };

  struct DeviceLevel {
    ImageLayout layout;
    opencl::Buffer evolved;  // level 0 has none: its evolved image is its smoothed one
    opencl::Buffer smoothed;
    opencl::Buffer response;
    cl_uint candidate_first = 0;
    cl_uint candidate_capacity = 0;
    cl_int first_half_tau = 0;  // the level's FED steps in half_taus_
    cl_int fed_bands = 0;      // where in_bands_, the bands of smooth_and_diffuse_in_bands
    cl_int hessian_bands = 0;  // and of hessian_in_bands
    bool exact_halving = false;  // levels that start an octave: a 2x2 mean, or the taps in area_table_
    cl_int area_x_spans = 0;
    cl_int area_y_spans = 0;
    const opencl::Buffer& evolved_image() const { return evolved ? evolved : smoothed; }
  };

  // A device command and the stage its duration counts towards.
  struct TimedEvent {
    double StageTimes::*stage;
    opencl::Event event;
  };

  // Allocates the buffers and tables of a plan geometry; a no-op while the geometry stays the same.
  void prepare(const ScaleSpacePlan& plan) {
    if (prepared_ && same_buffers(*prepared_, plan)) return;
    prepared_.reset();
    counts_.clear();
    levels_.clear();

    const std::vector<float> base = stages::gaussian_kernel(plan.base_kernel_size, plan.options.sigma0);
    const std::vector<float> unit = stages::gaussian_kernel(5, 1.0f);
    // One margin for every image: the farthest reach of a Gaussian, Scharr or Hessian tap (the second
    // derivatives' horizontal taps reach twice the radius).
    int reach = static_cast<int>(std::max(base.size(), unit.size()) / 2);
    for (const LevelGeometry& g : plan.levels) reach = std::max(reach, 2 * g.derivative_radius);
    const ImageLayout full(plan.width, plan.height, reach, vector_width_);

    std::size_t total_bytes = 0;
    const auto buffer = [&](std::size_t bytes, const char* what) {
      total_bytes += bytes;
      return allocate(bytes, what, total_bytes);
    };

    base_weights_ = upload_new(base, "Gaussian weights");
    unit_weights_ = upload_new(unit, "Gaussian weights");
    base_radius_ = static_cast<cl_int>(base.size() / 2);
    unit_radius_ = static_cast<cl_int>(unit.size() / 2);

    input_ = buffer(full.bytes(), "input image");
    input_bytes_ = buffer(full.bytes() / sizeof(float), "input image in bytes");
    start_ = buffer(full.bytes(), "octave start image");
    if (in_bands_) {
      // Shared by gaussian_in_bands and gradient_magnitude_in_bands, whose bands are at most the full
      // image's.
      const auto rows =
          static_cast<std::size_t>(std::max(opencl::gaussian_scratch_rows(), opencl::gradient_scratch_rows()));
      band_rows_ = buffer(sizeof(float) * rows * static_cast<std::size_t>(full.pitch) *
                              static_cast<std::size_t>(row_band_count(full)), "filter rows of the bands");
    } else {
      tmp_ = buffer(full.bytes(), "filter rows");
      fed_scratch_ = buffer(full.bytes(), "FED step image");
      conductivity_ = buffer(full.bytes(), "conductivity");
      hessian_vertical_ = buffer(3 * full.bytes(), "Hessian vertical passes");
      contrast_smoothed_ = buffer(full.bytes(), "contrast image");
    }
    magnitude_ = buffer(full.bytes(), "gradient magnitude");

    const auto bins = static_cast<std::size_t>(plan.options.contrast_bins);
    // One partial histogram per band of rows or per group of columns.
    const std::size_t partials = in_bands_ ? static_cast<std::size_t>(row_band_count(full))
                                           : static_cast<std::size_t>(plan.width);
    histogram_groups_ =
        static_cast<cl_int>(std::clamp<std::size_t>(kHistogramBudgetBytes / (bins * sizeof(cl_uint)), 1, partials));
    column_max_ = buffer(sizeof(cl_uint) * maxima_count(full), "column maxima");
    max_bits_ = buffer(sizeof(cl_uint), "maximum magnitude");
    partial_histograms_ = buffer(sizeof(cl_uint) * bins * static_cast<std::size_t>(histogram_groups_), "histograms");
    histogram_ = buffer(sizeof(cl_uint) * bins, "histogram");
    contrast_buffer_ = buffer(sizeof(cl_float), "contrast factor");
    counters_ = buffer(sizeof(cl_uint) * plan.level_count(), "candidate counters");

    device_levels_.clear();
    device_levels_.resize(plan.level_count());
    levels_.assign(plan.level_count(), {});
    std::vector<cl_int2> area_table;
    cl_uint candidate_total = 0;
    const auto compute_units = static_cast<int>(device_->device().compute_units);
    std::size_t hessian_row_floats = 1;
    for (std::size_t i = 0; i < plan.level_count(); ++i) {
      const LevelGeometry& g = plan.levels[i];
      DeviceLevel& d = device_levels_[i];
      d.layout = ImageLayout(g.width, g.height, reach, vector_width_);
      d.smoothed = buffer(d.layout.bytes(), "smoothed image");
      if (i > 0) d.evolved = buffer(d.layout.bytes(), "evolved image");
      d.response = buffer(d.layout.bytes(), "response");
      if (in_bands_) {
        // Next to each neighbour a band computes one response row beyond its own.
        d.hessian_bands = band_count(g.height, 1, compute_units);
        const auto scratch_rows = static_cast<std::size_t>(opencl::hessian_scratch_rows());
        hessian_row_floats = std::max(hessian_row_floats, static_cast<std::size_t>(d.hessian_bands) * scratch_rows *
                                                                static_cast<std::size_t>(d.layout.pitch));
      }
      // Strict 3x3 maxima are never 8-neighbours, so at most one per 2x2 block of the interior.
      const int inner_width = std::max(0, g.width - 2 * g.border);
      const int inner_height = std::max(0, g.height - 2 * g.border);
      d.candidate_first = candidate_total;
      d.candidate_capacity = static_cast<cl_uint>(((inner_width + 1) / 2) * ((inner_height + 1) / 2));
      candidate_total += d.candidate_capacity;
      if (plan.starts_octave(i)) {
        const LevelGeometry& previous = plan.levels[i - 1];
        d.exact_halving = previous.width == 2 * g.width && previous.height == 2 * g.height;
        if (!d.exact_halving) {
          d.area_x_spans = append_area_taps(area_table, stages::area_taps(previous.width, g.width));
          d.area_y_spans = append_area_taps(area_table, stages::area_taps(previous.height, g.height));
        }
      }
    }
    candidates_ = buffer(sizeof(Candidate) * std::max<cl_uint>(candidate_total, 1), "candidates");
    std::vector<float> half_taus;
    std::size_t ring_floats = 1;
    for (std::size_t i = 1; i < plan.level_count(); ++i) {
      DeviceLevel& d = device_levels_[i];
      d.first_half_tau = static_cast<cl_int>(half_taus.size());
      const std::vector<float>& taus = plan.fed_steps[i - 1];
      for (float tau : taus) half_taus.push_back(0.5f * tau);
      if (in_bands_ && !taus.empty()) {
        const int steps = static_cast<int>(taus.size());
        d.fed_bands = fed_band_count(d.layout.height, steps, compute_units);
        const auto ring_rows = static_cast<std::size_t>(opencl::fed_scratch_rows(steps));
        ring_floats = std::max(ring_floats, static_cast<std::size_t>(d.fed_bands) * ring_rows *
                                                static_cast<std::size_t>(d.layout.pitch));
      }
    }
    if (in_bands_) {
      fed_rings_ = buffer(sizeof(float) * ring_floats, "FED rings");
      hessian_rows_ = buffer(sizeof(float) * hessian_row_floats, "Hessian rows of the bands");
    }
    half_taus_ = half_taus.empty() ? opencl::Buffer() : upload_new(half_taus, "FED step sizes");

    area_table_ = area_table.empty() ? opencl::Buffer() : upload_new(area_table, "area resampling taps");

    check(clFinish(queue_.get()), "clFinish");  // the zero fills of the new buffers
    prepared_ = plan;
  }

  // The partial maxima of the magnitudes: one per band where in_bands_, else one per vector of columns
  // (column_maxima).
  std::size_t maxima_count(const ImageLayout& layout) const {
    if (in_bands_) return static_cast<std::size_t>(row_band_count(layout));
    return (static_cast<std::size_t>(layout.width) + static_cast<std::size_t>(vector_width_) - 1) /
           static_cast<std::size_t>(vector_width_);
  }

  // Appends the spans of one axis (then their taps) to the table; returns where the spans start.
  static cl_int append_area_taps(std::vector<cl_int2>& table, const std::vector<std::vector<stages::AreaTap>>& taps) {
    const std::size_t spans = table.size();
    table.resize(spans + taps.size());
    for (std::size_t o = 0; o < taps.size(); ++o) {
      table[spans + o] = {{static_cast<cl_int>(table.size()), static_cast<cl_int>(taps[o].size())}};
      for (const stages::AreaTap& tap : taps[o]) table.push_back({{tap.source, std::bit_cast<cl_int>(tap.weight)}});
    }
    return static_cast<cl_int>(spans);
  }

  // A zero-filled buffer (so that row margins hold finite values before anything writes them). Sizes
  // beyond the device's limits fail here with their size and the limit, before the driver is asked.
  opencl::Buffer allocate(std::size_t bytes, const char* what, std::size_t total_bytes) {
    const opencl::DeviceInfo& device = device_->device();
    const auto mib = [](double b) { return std::to_string(static_cast<long long>(std::ceil(b / (1 << 20)))) + " MiB"; };
    if (bytes > device.max_allocation || total_bytes > device.global_memory) {
      throw std::runtime_error("out of OpenCL device memory: the " + std::string(what) + " needs " +
                               mib(static_cast<double>(bytes)) + " (" + mib(static_cast<double>(total_bytes)) +
                               " in all), " + device.describe() + " allows " +
                               mib(static_cast<double>(device.max_allocation)) + " per buffer and has " +
                               mib(static_cast<double>(device.global_memory)));
    }
    cl_int status = CL_SUCCESS;
    opencl::Buffer buffer(clCreateBuffer(device_->context(), CL_MEM_READ_WRITE, bytes, nullptr, &status));
    check(status, "clCreateBuffer(" + std::string(what) + ", " + std::to_string(bytes) + " bytes)");
    const cl_uint zero = 0;
    check(clEnqueueFillBuffer(queue_.get(), buffer.get(), &zero, sizeof(zero), 0, bytes, 0, nullptr, nullptr),
          "clEnqueueFillBuffer(" + std::string(what) + ")");
    return buffer;
  }

  template <class T>
  opencl::Buffer upload_new(const std::vector<T>& values, const char* what) {
    cl_int status = CL_SUCCESS;
    opencl::Buffer buffer(clCreateBuffer(device_->context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                         sizeof(T) * values.size(), const_cast<T*>(values.data()), &status));
    check(status, "clCreateBuffer(" + std::string(what) + ")");
    return buffer;
  }

  // Every device command of one computation, in order: on queue_, and on response_queue_ for the
  // responses (hessian()).
  void enqueue_computation(const ScaleSpacePlan& plan, const cv::Mat& image) {
    const ImageLayout& full = device_levels_[0].layout;
    upload(image, full);
    const cl_uint zero = 0;
    cl_event fill = nullptr;
    check(clEnqueueFillBuffer(queue_.get(), counters_.get(), &zero, sizeof(zero), 0,
                              sizeof(cl_uint) * plan.level_count(), 0, nullptr, &fill),
          "clEnqueueFillBuffer(candidate counters)");
    events_.push_back({&StageTimes::candidates, opencl::Event(fill)});

    // Level 0: the Gaussian of the input; its evolved image is its smoothed one.
    hessian(plan, 0, smooth_level(plan, 0, input_, base_weights_, base_radius_));
    enqueue_contrast_factor(plan);

    for (std::size_t i = 1; i < plan.level_count(); ++i) {
      const DeviceLevel& d = device_levels_[i];
      const opencl::Buffer* start = &device_levels_[i - 1].evolved_image();
      if (plan.starts_octave(i)) {
        const ImageLayout& previous = device_levels_[i - 1].layout;
        if (d.exact_halving) {
          run_rows(&StageTimes::smoothing,
                   with_args(kernels_.area_halve, *start, previous.arg(), start_, d.layout.arg()), d.layout);
        } else {
          run(&StageTimes::smoothing,
              with_args(kernels_.area_resize, *start, previous.arg(), start_, d.layout.arg(), area_table_,
                        d.area_x_spans, d.area_y_spans),
              static_cast<std::size_t>(d.layout.width), static_cast<std::size_t>(d.layout.height));
        }
        start = &start_;
      }
      hessian(plan, i, smooth_and_diffuse(plan, i, *start));
    }

    cl_event read = nullptr;
    check(clEnqueueReadBuffer(queue_.get(), contrast_buffer_.get(), CL_FALSE, 0, sizeof(contrast_), &contrast_, 0,
                              nullptr, &read),
          "clEnqueueReadBuffer(contrast factor)");
    events_.push_back({&StageTimes::contrast, opencl::Event(read)});
    counts_.assign(plan.level_count(), 0);
    check(clEnqueueReadBuffer(response_queue_.get(), counters_.get(), CL_FALSE, 0, sizeof(cl_uint) * plan.level_count(),
                              counts_.data(), 0, nullptr, &read),
          "clEnqueueReadBuffer(candidate counters)");
    events_.push_back({&StageTimes::candidates, opencl::Event(read)});
  }

  // Floats go to input_ as they are; bytes go to input_bytes_, in input_'s layout, and unit_from_bytes
  // converts them on the device.
  void upload(const cv::Mat& image, const ImageLayout& layout) {
    const bool bytes = image.type() == CV_8UC1;
    const std::size_t pixel = bytes ? 1 : sizeof(float);
    const std::size_t buffer_origin[3] = {pixel * static_cast<std::size_t>(layout.margin), 0, 0};
    const std::size_t host_origin[3] = {0, 0, 0};
    const std::size_t region[3] = {pixel * static_cast<std::size_t>(layout.width),
                                   static_cast<std::size_t>(layout.height), 1};
    cl_event event = nullptr;
    check(clEnqueueWriteBufferRect(queue_.get(), (bytes ? input_bytes_ : input_).get(), CL_FALSE, buffer_origin,
                                   host_origin, region, pixel * static_cast<std::size_t>(layout.pitch), 0, image.step,
                                   0, image.data, 0, nullptr, &event),
          "clEnqueueWriteBufferRect(input image)");
    events_.push_back({&StageTimes::smoothing, opencl::Event(event)});
    if (bytes) {
      const auto scale = static_cast<float>(1.0 / 255.0);
      run_rows(&StageTimes::smoothing, with_args(kernels_.unit_from_bytes, input_bytes_, input_, layout.arg(), scale),
               layout);
    }
  }

  // The image of a buffer as a host matrix, mapped for reading until the next compute().
  cv::Mat1f map_image(const opencl::Buffer& buffer, const ImageLayout& layout, cl_bool blocking,
                      cl_event* event) const {
    cl_int status = CL_SUCCESS;
    void* pointer = clEnqueueMapBuffer(queue_.get(), buffer.get(), blocking, CL_MAP_READ, 0, layout.bytes(), 0, nullptr,
                                       event, &status);
    check(status, "clEnqueueMapBuffer(level image)");
    mappings_.push_back({buffer.get(), pointer});
    return cv::Mat1f(layout.height, layout.width, static_cast<float*>(pointer) + layout.margin,
                     sizeof(float) * static_cast<std::size_t>(layout.pitch));
  }

  // Ends every mapping before kernels write the buffers again; the host matrices over them are
  // released first.
  void unmap_all() {
    images_on_host_.store(false, std::memory_order_release);
    for (LevelImages& images : levels_) images = {};
    for (const Mapping& m : mappings_) {
      check(clEnqueueUnmapMemObject(queue_.get(), m.buffer, m.pointer, 0, nullptr, nullptr),
            "clEnqueueUnmapMemObject(level image)");
    }
    mappings_.clear();
  }

  // Launches `kernel` over columns x rows work-items, rounded up to whole work-groups (the kernels
  // ignore the work-items beyond); nothing for an empty range.
  void run(double StageTimes::*stage, cl_kernel kernel, std::size_t columns, std::size_t rows) {
    run_2d(stage, kernel, columns, rows, kGroupWidth);
  }

  // Launches a row kernel, one vector of pixels per work-item, over `pixels` columns (the image's width
  // unless given) and `rows` rows (the image's height unless given).
  void run_rows(double StageTimes::*stage, cl_kernel kernel, const ImageLayout& layout) {
    run_rows(stage, kernel, static_cast<std::size_t>(layout.width), static_cast<std::size_t>(layout.height));
  }
  void run_rows(double StageTimes::*stage, cl_kernel kernel, std::size_t pixels, std::size_t rows) {
    const auto width = static_cast<std::size_t>(vector_width_);
    run_2d(stage, kernel, (pixels + width - 1) / width, rows, row_group_width_);
  }

  void run_2d(double StageTimes::*stage, cl_kernel kernel, std::size_t columns, std::size_t rows,
              std::size_t group_width) {
    if (columns == 0 || rows == 0) return;
    const std::size_t local[2] = {group_width, group_height_};
    const std::size_t global[2] = {round_up(columns, local[0]), round_up(rows, local[1])};
    enqueue(stage, kernel, 2, global, local);
  }

  void run_1d(double StageTimes::*stage, cl_kernel kernel, std::size_t items) {
    const std::size_t local = std::min(kGroupItems1d, items);
    const std::size_t global = round_up(items, local);
    enqueue(stage, kernel, 1, &global, &local);
  }

  // Launches a kernel that runs a work-item per band of rows, one work-item per work-group.
  void run_bands(double StageTimes::*stage, cl_kernel kernel, cl_int bands) {
    const std::size_t global = static_cast<std::size_t>(bands);
    const std::size_t one = 1;
    enqueue(stage, kernel, 1, &global, &one);
  }

  // Bands of rows for the band kernels other than the FED's, which recompute nothing at the bands'
  // edges: kBandsPerComputeUnit per compute unit, so that a core that started late still finds work,
  // at most one per row.
  cl_int row_band_count(const ImageLayout& layout) const {
    return static_cast<cl_int>(std::min<std::size_t>(static_cast<std::size_t>(layout.height),
                                                     kBandsPerComputeUnit * device_->device().compute_units));
  }

  // The command enqueued last, for a command on the other queue to wait for.
  cl_event last_command() const { return events_.back().event.get(); }

  void enqueue(double StageTimes::*stage, cl_kernel kernel, cl_uint dimensions, const std::size_t* global,
               const std::size_t* local) {
    cl_event event = nullptr;
    check_kernel_call(
        clEnqueueNDRangeKernel(active_queue_, kernel, dimensions, nullptr, global, local, 0, nullptr, &event),
        "clEnqueueNDRangeKernel", kernel);
    events_.push_back({stage, opencl::Event(event)});
  }

  // dst = Gaussian of src (replicate border), dst's margins then filled by `border` as far as `reach`
  // (none for 0). Where the work runs in bands, one launch of gaussian_in_bands; elsewhere the vertical
  // pass into tmp_, its margins replicated, the horizontal pass, and dst's margins.
  void gaussian(const opencl::Buffer& src, const opencl::Buffer& dst, const ImageLayout& layout,
                const opencl::Buffer& weights, cl_int radius, double StageTimes::*stage, cl_int border, cl_int reach) {
    if (in_bands_) {
      const cl_int bands = row_band_count(layout);
      run_bands(stage,
                with_args(kernels_.gaussian_in_bands, src, dst, band_rows_, layout.arg(), weights, radius, bands,
                          border, reach),
                bands);
      return;
    }
    run_rows(stage, with_args(kernels_.gaussian_columns, src, tmp_, layout.arg(), weights, radius), layout);
    extend(tmp_, layout, kBorderReplicate, radius, stage);
    run_rows(stage, with_args(kernels_.gaussian_rows, tmp_, dst, layout.arg(), weights, radius), layout);
    if (reach > 0) extend(dst, layout, border, reach, stage);
  }

  // Fills the margins of `image` by the border rule as far as `reach` columns.
  void extend(const opencl::Buffer& image, const ImageLayout& layout, cl_int border, cl_int reach,
              double StageTimes::*stage) {
    run_1d(stage, with_args(kernels_.extend_rows, image, layout.arg(), border, reach),
           static_cast<std::size_t>(layout.height));
  }

  // The smoothed image of level i from `src`, with the margins that Scharr (reach 1) and the Hessian
  // derivatives (reach s) read across its left and right borders (Reflect101). Returns the command that
  // completes it.
  cl_event smooth_level(const ScaleSpacePlan& plan, std::size_t i, const opencl::Buffer& src,
                        const opencl::Buffer& weights, cl_int radius) {
    const DeviceLevel& d = device_levels_[i];
    gaussian(src, d.smoothed, d.layout, weights, radius, &StageTimes::smoothing, kBorderReflect101,
             smoothed_reach(plan, i));
    return last_command();
  }

  static cl_int smoothed_reach(const ScaleSpacePlan& plan, std::size_t i) {
    return std::max(1, plan.levels[i].derivative_radius);
  }

  void enqueue_contrast_factor(const ScaleSpacePlan& plan) {
    const DetectorOptions& o = plan.options;
    const ImageLayout& full = device_levels_[0].layout;
    const auto contrast = &StageTimes::contrast;
    const auto bins = static_cast<cl_int>(o.contrast_bins);
    const std::size_t maxima = maxima_count(full);
    if (in_bands_) {
      run_bands(contrast,
                with_args(kernels_.gradient_magnitude_in_bands, input_, magnitude_, band_rows_, full.arg(),
                          unit_weights_, unit_radius_, static_cast<cl_int>(maxima), column_max_),
                static_cast<cl_int>(maxima));
    } else {
      gaussian(input_, contrast_smoothed_, full, unit_weights_, unit_radius_, contrast, kBorderReplicate, 0);
      run_rows(contrast, with_args(kernels_.gradient_magnitude, contrast_smoothed_, magnitude_, full.arg()), full);
      run_1d(contrast, with_args(kernels_.column_maxima, magnitude_, full.arg(), column_max_), maxima);
    }
    run_1d(contrast, with_args(kernels_.reduce_maxima, column_max_, static_cast<cl_int>(maxima), max_bits_), 1);
    if (in_bands_) {
      run_bands(contrast,
                with_args(kernels_.magnitude_histogram_in_bands, magnitude_, full.arg(), max_bits_, bins,
                          histogram_groups_, partial_histograms_),
                histogram_groups_);
    } else {
      run_1d(contrast,
             with_args(kernels_.magnitude_histogram, magnitude_, full.arg(), max_bits_, bins, histogram_groups_,
                       partial_histograms_),
             static_cast<std::size_t>(histogram_groups_));
    }
    run_1d(contrast, with_args(kernels_.reduce_histogram, partial_histograms_, bins, histogram_groups_, histogram_),
           static_cast<std::size_t>(bins));
    // percentile = fraction 2^exponent with fraction in [0.5, 1): a 24-bit integer mantissa times 2^-shift.
    int exponent = 0;
    const float fraction = std::frexp(o.contrast_percentile, &exponent);
    const auto mantissa = static_cast<cl_ulong>(std::ldexp(fraction, 24));
    const auto shift = static_cast<cl_int>(std::min(63, 24 - exponent));
    run_1d(contrast,
           with_args(kernels_.contrast_from_histogram, histogram_, bins, max_bits_, mantissa, shift,
                     stages::kFlatImageContrast, contrast_buffer_),
           1);
  }

  // The response of level i and its candidates on response_queue_, after `smoothed`, the command on
  // queue_ that completed the level's smoothed image: the device may compute them while it diffuses the
  // level and smooths and diffuses the next ones, which write no buffer they read.
  void hessian(const ScaleSpacePlan& plan, std::size_t i, cl_event smoothed) {
    check(clEnqueueBarrierWithWaitList(response_queue_.get(), 1, &smoothed, nullptr), "clEnqueueBarrierWithWaitList");
    active_queue_ = response_queue_.get();
    enqueue_response(plan, i);
    active_queue_ = queue_.get();
  }

  // The response of level i from its smoothed image and its candidates: in bands one launch of
  // hessian_in_bands, in whole-image passes the first derivatives, the determinant and find_candidates.
  void enqueue_response(const ScaleSpacePlan& plan, std::size_t i) {
    const DeviceLevel& d = device_levels_[i];
    const LevelGeometry& g = plan.levels[i];
    const cl_int s = g.derivative_radius;
    const std::vector<float> smoothing = stages::derivative_smoothing_kernel(s);
    const float edge = smoothing.front();
    const float centre = smoothing[static_cast<std::size_t>(s)];
    const auto sf = static_cast<float>(s);
    const float scale = sf * sf * sf * sf;
    const auto hessian_stage = &StageTimes::hessian;
    const auto border = static_cast<cl_int>(g.border);
    const auto level = static_cast<cl_int>(i);
    const auto first = static_cast<cl_int>(d.candidate_first);
    if (in_bands_) {
      run_bands(hessian_stage,
                with_args(kernels_.hessian_in_bands, d.smoothed, d.response, hessian_rows_, d.layout.arg(), s, edge,
                          centre, scale, d.hessian_bands, border, plan.options.threshold, counters_, level,
                          candidates_, first, d.candidate_capacity),
                d.hessian_bands);
      return;
    }
    run_rows(hessian_stage,
             with_args(kernels_.hessian_vertical, d.smoothed, hessian_vertical_, d.layout.arg(), s, edge, centre),
             d.layout);
    // The three vertical passes lie one above the other: one image of three times the height for the margins.
    ImageLayout all_three = d.layout;
    all_three.height *= 3;
    extend(hessian_vertical_, all_three, kBorderReflect101, 2 * s, hessian_stage);
    run_rows(hessian_stage,
             with_args(kernels_.hessian_determinant, hessian_vertical_, d.response, d.layout.arg(), s, edge, centre,
                       scale),
             d.layout);
    const int inner_width = g.width - 2 * g.border;
    const int inner_height = g.height - 2 * g.border;
    if (inner_width <= 0 || inner_height <= 0) return;
    run_rows(&StageTimes::candidates,
             with_args(kernels_.find_candidates, d.response, d.layout.arg(), border, plan.options.threshold, counters_,
                       level, candidates_, first, d.candidate_capacity),
             static_cast<std::size_t>(inner_width), static_cast<std::size_t>(inner_height));
  }

  // The smoothed image of level i and its FED steps from `start` into its evolved image. Where in_bands_
  // (and the level has steps), one launch of smooth_and_diffuse_in_bands: a work-item per band, each a
  // row wavefront in its core's cache. Elsewhere the Gaussian, the conductivity image, then a launch of
  // fed_steps_in_tiles per fed_tiles_.steps steps, ping-ponging with fed_scratch_ so that the last launch
  // lands in the evolved image, or one launch for all the steps where one work-group covers the level in
  // a few sweeps. Returns the command that completes the smoothed image.
  cl_event smooth_and_diffuse(const ScaleSpacePlan& plan, std::size_t i, const opencl::Buffer& start) {
    const DeviceLevel& d = device_levels_[i];
    const std::vector<float>& taus = plan.fed_steps[i - 1];
    const auto octave = static_cast<cl_int>(plan.levels[i].octave);
    const cl_int diffusivity = diffusivity_code(plan.options.diffusivity);
    const auto diffusion = &StageTimes::diffusion;
    if (in_bands_ && !taus.empty()) {
      run_bands(diffusion,
                with_args(kernels_.smooth_and_diffuse_in_bands, start, d.smoothed, d.evolved, fed_rings_,
                          d.layout.arg(), unit_weights_, unit_radius_, smoothed_reach(plan, i), contrast_buffer_,
                          octave, diffusivity, half_taus_, d.first_half_tau, static_cast<cl_int>(taus.size()),
                          d.fed_bands),
                d.fed_bands);
      return last_command();
    }
    const cl_event smoothed = smooth_level(plan, i, start, unit_weights_, unit_radius_);
    if (taus.empty()) {
      cl_event event = nullptr;
      check(clEnqueueCopyBuffer(queue_.get(), start.get(), d.evolved.get(), 0, 0, d.layout.bytes(), 0, nullptr, &event),
            "clEnqueueCopyBuffer(evolved image)");
      events_.push_back({diffusion, opencl::Event(event)});
      return smoothed;
    }
    run_rows(&StageTimes::conductivity,
             with_args(kernels_.conductivity, d.smoothed, conductivity_, d.layout.arg(), contrast_buffer_, octave,
                       diffusivity),
             d.layout);
    const std::size_t group[2] = {row_group_width_, group_height_};
    const std::size_t group_pixels = group[0] * group[1] * static_cast<std::size_t>(vector_width_);
    if (static_cast<std::size_t>(d.layout.width) * static_cast<std::size_t>(d.layout.height) <=
        kOneGroupFedSweeps * group_pixels) {
      enqueue(diffusion,
              with_args(kernels_.fed_steps_in_one_group, start, d.evolved, fed_scratch_, conductivity_,
                        d.layout.arg(), half_taus_, d.first_half_tau, static_cast<cl_int>(taus.size())),
              2, group, group);
      return smoothed;
    }
    // fed_tiles_.steps steps a launch, the last launch into the evolved image.
    const auto steps = static_cast<cl_int>(taus.size());
    const cl_int launches = (steps + fed_tiles_.steps - 1) / fed_tiles_.steps;
    const std::size_t tile_group[2] = {kFedTileVectors, group_height_};
    const auto ceil_div = [](int n, int divisor) { return static_cast<std::size_t>((n + divisor - 1) / divisor); };
    const std::size_t columns = ceil_div(d.layout.width, vector_width_);
    const std::size_t tile_grid[2] = {round_up(columns, kFedTileVectors),
                                      ceil_div(d.layout.height, fed_tiles_.rows) * group_height_};
    const opencl::Buffer* from = &start;
    for (cl_int launch = 0; launch < launches; ++launch) {
      const opencl::Buffer* to = (launches - 1 - launch) % 2 == 0 ? &d.evolved : &fed_scratch_;
      const cl_int first_step = launch * fed_tiles_.steps;
      const cl_int launch_steps = std::min(fed_tiles_.steps, steps - first_step);
      const LocalBytes region{fed_tile_region_bytes(launch_steps, fed_tiles_.rows)};
      enqueue(diffusion,
              with_args(kernels_.fed_steps_in_tiles, *from, *to, conductivity_, d.layout.arg(), half_taus_,
                        d.first_half_tau + first_step, launch_steps, fed_tiles_.rows, region, region, region),
              2, tile_grid, tile_group);
      from = to;
    }
    return smoothed;
  }

  // The bytes of each of fed_steps_in_tiles's three local images for `steps` steps and tiles of `rows`
  // rows (the kernel's comment has the layout).
  std::size_t fed_tile_region_bytes(cl_int steps, cl_int rows) const {
    const cl_int halo_vectors = (steps + vector_width_ - 1) / vector_width_;
    const auto pitch = (static_cast<std::size_t>(kFedTileVectors) + 2 * static_cast<std::size_t>(halo_vectors) + 2) *
                       static_cast<std::size_t>(vector_width_);
    return sizeof(float) * pitch * static_cast<std::size_t>(rows + 2 * steps);
  }

  // The most steps a launch, then the tallest tiles, whose three local images fit the device's local
  // memory: 4 steps on tiles of 32 rows use 38 KiB with float4 (a GPU's 48), computing 1.4 times the
  // pixels a tile writes, for a quarter of the launches and of the image traffic of a launch per step.
  void choose_fed_tiles() {
    const auto rows_of = [&](cl_int groups) { return static_cast<cl_int>(groups * group_height_); };
    for (const FedTiles candidate : {FedTiles{4, rows_of(4)}, FedTiles{4, rows_of(2)}, FedTiles{2, rows_of(2)},
                                     FedTiles{2, rows_of(1)}, FedTiles{1, rows_of(1)}}) {
      if (3 * fed_tile_region_bytes(candidate.steps, candidate.rows) <= device_->device().local_memory) {
        fed_tiles_ = candidate;
        return;
      }
    }
    throw std::runtime_error("OpenCL device " + device_->device().describe() + " has " +
                             std::to_string(device_->device().local_memory) +
                             " bytes of local memory, fewer than the FED tiles of whole-image passes need (" +
                             std::to_string(3 * fed_tile_region_bytes(1, rows_of(1))) + ")");
  }

  void add_event_times(StageTimes& times) {
    for (const TimedEvent& e : events_) {
      cl_ulong start = 0;
      cl_ulong end = 0;
      check(clGetEventProfilingInfo(e.event.get(), CL_PROFILING_COMMAND_START, sizeof(start), &start, nullptr),
            "clGetEventProfilingInfo");
      check(clGetEventProfilingInfo(e.event.get(), CL_PROFILING_COMMAND_END, sizeof(end), &end, nullptr),
            "clGetEventProfilingInfo");
      times.*e.stage += static_cast<double>(end - start) * 1e-6;
    }
    events_.clear();
  }

  std::shared_ptr<const opencl::DeviceContext> device_;
  Kernels kernels_;
  opencl::Queue queue_;
  opencl::Queue response_queue_;
  cl_command_queue active_queue_ = nullptr;  // where enqueue() puts its commands: one of the two
  int vector_width_ = 4;
  struct FedTiles {
    cl_int steps;  // FED steps a launch of fed_steps_in_tiles
    cl_int rows;   // rows of a tile
  };
  FedTiles fed_tiles_{1, 8};
  std::size_t row_group_width_ = 32;
  std::size_t group_height_ = 8;
  // Whether the stages run a work-item per band of rows (the *_in_bands kernels), each band's passes in
  // its core's cache (OpenClSchedule::Bands), or a launch per pass over the whole image, a vector per
  // work-item (WholeImage).
  bool in_bands_ = false;

  std::optional<ScaleSpacePlan> prepared_;
  opencl::Buffer base_weights_, unit_weights_;
  cl_int base_radius_ = 0;
  cl_int unit_radius_ = 0;
  opencl::Buffer input_, input_bytes_, tmp_, band_rows_, start_, fed_scratch_, conductivity_, hessian_vertical_,
      contrast_smoothed_, magnitude_;
  opencl::Buffer column_max_, max_bits_, partial_histograms_, histogram_, contrast_buffer_;
  cl_int histogram_groups_ = 1;
  opencl::Buffer counters_, candidates_, area_table_, half_taus_, fed_rings_, hessian_rows_;
  std::vector<DeviceLevel> device_levels_;
  std::vector<TimedEvent> events_;

  // Host views of the level images, mapped when level() asks.
  mutable std::vector<LevelImages> levels_;
  std::vector<cl_uint> counts_;
  float contrast_ = 0.0f;
  // Whether the evolved and smoothed images of the last computation are mapped.
  mutable std::atomic<bool> images_on_host_{false};
  struct Mapping {
    cl_mem buffer;
    void* pointer;
  };
  mutable std::vector<Mapping> mappings_;
  mutable std::mutex download_mutex_;
};

}  // namespace

std::unique_ptr<ScaleSpaceBackend> make_opencl_backend(const OpenClOptions& options) {
  return std::make_unique<OpenClBackend>(options);
}

BackendChoice choose_auto_backend(const OpenClOptions& options) {
  std::string reason;
  try {
    const opencl::DeviceInfo device = opencl::select_device(options.device);
    if (device.is_gpu()) {
      std::unique_ptr<ScaleSpaceBackend> backend = make_opencl_backend(options);
      std::string description = "auto: " + backend->description();
      return {std::move(backend), std::move(description)};
    }
    reason = "the OpenCL device " + device.describe() + " is not a GPU";
  } catch (const std::exception& e) {
    reason = e.what();
  }
  return {make_cpu_backend(), "auto: cpu (no OpenCL GPU: " + reason + ")"};
}

}  // namespace kazeslam::scalespace
