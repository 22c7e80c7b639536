// The cpu backend: the plan executed row by row, each row pass a Highway SIMD kernel (cpu_kernels.hpp)
// and the rows of a pass spread over the TBB arena in bands. Every pixel is computed by the same
// instructions whatever the banding, so the output does not depend on the thread count.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include "kazeslam/scalespace/stages.hpp"
#include "scalespace/backends.hpp"
#include "scalespace/cpu_kernels.hpp"
#include "scalespace/stopwatch.hpp"

namespace kazeslam::scalespace {

namespace {

using stages::Border;
using stages::border_index;

// A 1-D kernel as (offset, weight) pairs; zero weights are left out.
struct Taps {
  std::vector<int> offsets;
  std::vector<float> weights;

  static Taps from_kernel(const std::vector<float>& kernel) {
    Taps taps;
    const int radius = static_cast<int>(kernel.size()) / 2;
    for (int i = 0; i < static_cast<int>(kernel.size()); ++i) {
      if (kernel[i] != 0.0f) {
        taps.offsets.push_back(i - radius);
        taps.weights.push_back(kernel[i]);
      }
    }
    return taps;
  }
  int radius() const {
    int r = 0;
    for (int o : offsets) r = std::max(r, std::abs(o));
    return r;
  }
  int count() const { return static_cast<int>(offsets.size()); }
};

struct SeparableKernel {
  Taps vertical;
  Taps horizontal;
  Border border;
};

// Bands of at least this many pixels: smaller tasks cost more in scheduling than they save.
constexpr int kPixelsPerTask = 16384;

// Per-thread row buffers, grown on first use and then reused.
struct RowScratch {
  std::vector<float> padded[2];
  std::vector<float> rows[3];
  std::vector<const float*> row_pointers;
  std::vector<float> weights;

  void reserve(int width, int pad) {
    for (auto& p : padded) p.resize(width + 2 * pad);
    for (auto& r : rows) r.resize(width);
  }
};

// Extends a row in place by `pad` pixels on each side following the border rule.
void extend_row(float* row, int n, int pad, Border border) {
  for (int i = 1; i <= pad; ++i) {
    row[-i] = row[border_index(-i, n, border)];
    row[n - 1 + i] = row[border_index(n - 1 + i, n, border)];
  }
}

class CpuBackend final : public ScaleSpaceBackend {
 public:
  BackendKind kind() const override { return BackendKind::Cpu; }

  void compute(const ScaleSpacePlan& plan, const cv::Mat1f& image, StageTimes& times) override {
    prepare(plan);
    const DetectorOptions& o = plan.options;
    Stopwatch clock;

    filter(image, base_gaussian_, levels_[0].smoothed);
    levels_[0].evolved = levels_[0].smoothed;
    times.smoothing += clock.lap_ms();

    contrast_ = contrast_factor(image, o.contrast_percentile, o.contrast_bins);
    times.contrast += clock.lap_ms();

    float k = contrast_;
    for (std::size_t i = 1; i < plan.level_count(); ++i) {
      const LevelGeometry& g = plan.levels[i];
      LevelImages& level = levels_[i];
      cv::Mat1f start = levels_[i - 1].evolved;
      if (plan.starts_octave(i)) {
        start = view(start_buffer_, g);
        area_halve(levels_[i - 1].evolved, start);
        k *= 0.75f;
      }
      filter(start, unit_gaussian_, level.smoothed);
      times.smoothing += clock.lap_ms();

      cv::Mat1f flow = view(flow_buffer_, g);
      conductivity(level.smoothed, k, o.diffusivity, flow);
      times.conductivity += clock.lap_ms();

      diffuse(start, flow, plan.fed_steps[i - 1], level.evolved);
      times.diffusion += clock.lap_ms();
    }

    tbb::parallel_for(std::size_t{0}, plan.level_count(), [&](std::size_t i) { hessian(plan, i); });
    times.hessian += clock.lap_ms();
  }

  void find_candidates(const ScaleSpacePlan& plan, std::vector<std::vector<Candidate>>& per_level,
                       StageTimes& times) const override {
    Stopwatch clock;
    per_level.resize(plan.level_count());
    const float threshold = plan.options.threshold;
    tbb::parallel_for(std::size_t{0}, plan.level_count(), [&](std::size_t i) {
      std::vector<Candidate>& out = per_level[i];
      out.clear();
      const cv::Mat1f& r = levels_[i].response;
      const int border = plan.levels[i].border;
      std::vector<std::uint32_t>& maxima = maxima_.local();
      maxima.resize(r.cols);
      for (int y = border; y < r.rows - border; ++y) {
        const std::size_t found = cpu::local_maxima_row(r[y - 1], r[y], r[y + 1], static_cast<std::size_t>(border),
                                                        static_cast<std::size_t>(r.cols - border), threshold,
                                                        maxima.data());
        for (std::size_t j = 0; j < found; ++j) {
          const auto x = static_cast<int>(maxima[j]);
          out.push_back({x, y, r(y, x)});
        }
      }
    });
    times.candidates += clock.lap_ms();
  }

  const LevelImages& level(std::size_t index) const override { return levels_.at(index); }
  float contrast_factor() const override { return contrast_; }

 private:
  // Allocates the buffers and kernels of a plan geometry; a no-op while the geometry stays the same.
  void prepare(const ScaleSpacePlan& plan) {
    if (plan.width == width_ && plan.height == height_ && plan.levels.size() == levels_.size() &&
        plan.options.sigma0 == sigma0_ && plan.options.derivative_factor == derivative_factor_) {
      return;
    }
    width_ = plan.width;
    height_ = plan.height;
    sigma0_ = plan.options.sigma0;
    derivative_factor_ = plan.options.derivative_factor;

    const auto gaussian = [](int size, float sigma) {
      const std::vector<float> k = stages::gaussian_kernel(size, sigma);
      return SeparableKernel{Taps::from_kernel(k), Taps::from_kernel(k), Border::Replicate};
    };
    base_gaussian_ = gaussian(plan.base_kernel_size, plan.options.sigma0);
    unit_gaussian_ = gaussian(5, 1.0f);
    const std::vector<float> scharr_smooth{3.0f, 10.0f, 3.0f};
    const std::vector<float> scharr_diff{-1.0f, 0.0f, 1.0f};
    scharr_x_ = {Taps::from_kernel(scharr_smooth), Taps::from_kernel(scharr_diff), Border::Reflect101};
    scharr_y_ = {Taps::from_kernel(scharr_diff), Taps::from_kernel(scharr_smooth), Border::Reflect101};

    pad_ = std::max(base_gaussian_.horizontal.radius(), 2);
    levels_.assign(plan.level_count(), {});
    derivatives_.assign(plan.level_count(), {});
    for (std::size_t i = 0; i < plan.level_count(); ++i) {
      const LevelGeometry& g = plan.levels[i];
      levels_[i].evolved.create(g.height, g.width);
      levels_[i].smoothed.create(g.height, g.width);
      levels_[i].response.create(g.height, g.width);
      const int s = g.derivative_radius;
      const Taps smooth = Taps::from_kernel(stages::derivative_smoothing_kernel(s));
      const Taps diff = Taps::from_kernel(stages::derivative_difference_kernel(s));
      derivatives_[i].dx = {smooth, diff, Border::Reflect101};
      derivatives_[i].dy = {diff, smooth, Border::Reflect101};
      derivatives_[i].lx.create(g.height, g.width);
      derivatives_[i].ly.create(g.height, g.width);
      pad_ = std::max(pad_, s);
    }
    const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
    flow_buffer_.resize(pixels);
    start_buffer_.resize(pixels);
    magnitude_.create(height_, width_);
    smoothed_input_.create(height_, width_);
    for (RowScratch& s : scratch_) s.reserve(width_, pad_);
  }

  static cv::Mat1f view(std::vector<float>& buffer, const LevelGeometry& g) {
    return cv::Mat1f(g.height, g.width, buffer.data());
  }

  RowScratch& local_scratch() {
    RowScratch& s = scratch_.local();
    if (static_cast<int>(s.rows[0].size()) < width_) s.reserve(width_, pad_);
    return s;
  }

  template <class RowFunction>
  void for_each_row(int rows, int cols, const RowFunction& row_function) {
    const int grain = std::max(1, kPixelsPerTask / std::max(cols, 1));
    tbb::parallel_for(tbb::blocked_range<int>(0, rows, grain), [&](const tbb::blocked_range<int>& band) {
      RowScratch& scratch = local_scratch();
      for (int y = band.begin(); y < band.end(); ++y) row_function(y, scratch);
    });
  }

  // One output row of a separable filter: the vertical taps combine source rows into a padded scratch
  // row, the horizontal taps run along it.
  void filter_row(const cv::Mat1f& src, int y, const SeparableKernel& k, RowScratch& scratch, float* out) const {
    const int n = src.cols;
    scratch.row_pointers.resize(k.vertical.count());
    for (int j = 0; j < k.vertical.count(); ++j) {
      scratch.row_pointers[j] = src[border_index(y + k.vertical.offsets[j], src.rows, k.border)];
    }
    float* mid = scratch.padded[0].data() + pad_;
    cpu::weighted_sum_rows(scratch.row_pointers.data(), k.vertical.weights.data(), k.vertical.count(), mid, n);
    extend_row(mid, n, pad_, k.border);
    cpu::tap_row(mid, k.horizontal.offsets.data(), k.horizontal.weights.data(), k.horizontal.count(), out, n);
  }

  void filter(const cv::Mat1f& src, const SeparableKernel& k, cv::Mat1f& dst) {
    for_each_row(src.rows, src.cols, [&](int y, RowScratch& s) { filter_row(src, y, k, s, dst[y]); });
  }

  float contrast_factor(const cv::Mat1f& image, float percentile, int bins) {
    filter(image, unit_gaussian_, smoothed_input_);
    const int n = image.cols;
    const int interior_rows = std::max(0, image.rows - 2);
    const int interior_cols = std::max(0, n - 2);
    if (interior_rows == 0 || interior_cols == 0) return stages::kFlatImageContrast;
    for_each_row(interior_rows, n, [&](int row, RowScratch& s) {
      const int y = row + 1;
      filter_row(smoothed_input_, y, scharr_x_, s, s.rows[0].data());
      filter_row(smoothed_input_, y, scharr_y_, s, s.rows[1].data());
      cpu::magnitude_row(s.rows[0].data(), s.rows[1].data(), magnitude_[y], n);
    });
    const auto rows = tbb::blocked_range<int>(1, image.rows - 1, std::max(1, kPixelsPerTask / n));
    const float max_magnitude = tbb::parallel_reduce(
        rows, 0.0f,
        [&](const tbb::blocked_range<int>& band, float m) {
          for (int y = band.begin(); y < band.end(); ++y) {
            for (int x = 1; x < n - 1; ++x) m = std::max(m, magnitude_(y, x));
          }
          return m;
        },
        [](float a, float b) { return std::max(a, b); });
    if (max_magnitude == 0.0f) return stages::kFlatImageContrast;
    const std::vector<long> histogram = tbb::parallel_reduce(
        rows, std::vector<long>(bins, 0),
        [&](const tbb::blocked_range<int>& band, std::vector<long> h) {
          for (int y = band.begin(); y < band.end(); ++y) {
            for (int x = 1; x < n - 1; ++x) ++h[stages::magnitude_bin(magnitude_(y, x), max_magnitude, bins)];
          }
          return h;
        },
        [](std::vector<long> a, const std::vector<long>& b) {
          for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
          return a;
        });
    return stages::contrast_from_histogram(histogram, max_magnitude, percentile);
  }

  void area_halve(const cv::Mat1f& src, cv::Mat1f& dst) {
    const auto x_taps = stages::area_taps(src.cols, dst.cols);
    const auto y_taps = stages::area_taps(src.rows, dst.rows);
    for_each_row(dst.rows, src.cols, [&](int y, RowScratch& s) {
      s.row_pointers.clear();
      std::vector<float>& weights = s.weights;
      weights.clear();
      for (const stages::AreaTap& t : y_taps[y]) {
        s.row_pointers.push_back(src[t.source]);
        weights.push_back(t.weight);
      }
      float* mixed = s.rows[0].data();
      cpu::weighted_sum_rows(s.row_pointers.data(), weights.data(), static_cast<int>(weights.size()), mixed, src.cols);
      float* out = dst[y];
      for (int x = 0; x < dst.cols; ++x) {
        float sum = 0.0f;
        for (const stages::AreaTap& t : x_taps[x]) sum += t.weight * mixed[t.source];
        out[x] = sum;
      }
    });
  }

  void conductivity(const cv::Mat1f& smoothed, float k, Diffusivity diffusivity, cv::Mat1f& flow) {
    for_each_row(smoothed.rows, smoothed.cols, [&](int y, RowScratch& s) {
      filter_row(smoothed, y, scharr_x_, s, s.rows[0].data());
      filter_row(smoothed, y, scharr_y_, s, s.rows[1].data());
      cpu::conductivity_row(s.rows[0].data(), s.rows[1].data(), k, diffusivity, flow[y], smoothed.cols);
    });
  }

  // The FED steps of one level from `start` into `result`, temporally blocked: each band of rows loads
  // its rows plus a halo of one row per step, runs every step in a private buffer (the valid rows shrink
  // by one per step on sides that are not the image border), and writes back its own rows. One parallel
  // region per level instead of one per step, and the band stays in cache across the steps. The halo
  // rows are computed by the same instructions as in the neighbouring band, so the result does not
  // depend on the banding.
  void diffuse(const cv::Mat1f& start, const cv::Mat1f& flow, const std::vector<float>& taus, cv::Mat1f& result) {
    const int rows = start.rows;
    const int cols = start.cols;
    const int halo = static_cast<int>(taus.size());
    if (halo == 0) return start.copyTo(result);
    // Bands at least 8 halos tall keep the redundant halo work under 25%.
    const int max_bands = std::max(1, rows / (8 * halo));
    const int bands = std::min(max_bands, 2 * tbb::this_task_arena::max_concurrency());
    tbb::parallel_for(0, bands, [&](int band) {
      const int begin = rows * band / bands;
      const int end = rows * (band + 1) / bands;
      const int first = std::max(0, begin - halo);
      const int last = std::min(rows, end + halo);
      FedBuffers& buffers = fed_buffers_.local();
      for (auto& b : buffers) b.resize(static_cast<std::size_t>(last - first) * cols);
      const auto row_of = [&](std::vector<float>& buffer, int y) { return buffer.data() + (y - first) * cols; };
      for (int y = first; y < last; ++y) std::copy_n(start[y], cols, row_of(buffers[0], y));

      int valid_begin = first;
      int valid_end = last;
      for (std::size_t j = 0; j < taus.size(); ++j) {
        std::vector<float>& from = buffers[j % 2];
        std::vector<float>& to = buffers[(j + 1) % 2];
        if (valid_begin > 0) ++valid_begin;
        if (valid_end < rows) --valid_end;
        for (int y = valid_begin; y < valid_end; ++y) {
          const int up = std::max(y - 1, 0);
          const int down = std::min(y + 1, rows - 1);
          cpu::fed_row(row_of(from, up), row_of(from, y), row_of(from, down), flow[up], flow[y], flow[down],
                       0.5f * taus[j], row_of(to, y), static_cast<std::size_t>(cols));
        }
      }
      std::vector<float>& final_state = buffers[taus.size() % 2];
      for (int y = begin; y < end; ++y) std::copy_n(row_of(final_state, y), cols, result[y]);
    });
  }

  void hessian(const ScaleSpacePlan& plan, std::size_t i) {
    const cv::Mat1f& smoothed = levels_[i].smoothed;
    Derivatives& d = derivatives_[i];
    const int n = smoothed.cols;
    for_each_row(smoothed.rows, n, [&](int y, RowScratch& s) {
      filter_row(smoothed, y, d.dx, s, d.lx[y]);
      filter_row(smoothed, y, d.dy, s, d.ly[y]);
    });
    const float s = static_cast<float>(plan.levels[i].derivative_radius);
    const float s4 = s * s * s * s;
    for_each_row(smoothed.rows, n, [&](int y, RowScratch& scratch) {
      float* lxx = scratch.rows[0].data();
      float* lxy = scratch.rows[1].data();
      float* lyy = scratch.rows[2].data();
      filter_row(d.lx, y, d.dx, scratch, lxx);
      filter_row(d.lx, y, d.dy, scratch, lxy);
      filter_row(d.ly, y, d.dy, scratch, lyy);
      cpu::determinant_row(lxx, lyy, lxy, s4, levels_[i].response[y], n);
    });
  }

  struct Derivatives {
    SeparableKernel dx;
    SeparableKernel dy;
    cv::Mat1f lx;
    cv::Mat1f ly;
  };

  int width_ = 0;
  int height_ = 0;
  float sigma0_ = 0.0f;
  float derivative_factor_ = 0.0f;
  int pad_ = 0;
  SeparableKernel base_gaussian_;
  SeparableKernel unit_gaussian_;
  SeparableKernel scharr_x_;
  SeparableKernel scharr_y_;
  std::vector<LevelImages> levels_;
  std::vector<Derivatives> derivatives_;
  std::vector<float> flow_buffer_;
  std::vector<float> start_buffer_;
  cv::Mat1f magnitude_;
  cv::Mat1f smoothed_input_;
  tbb::enumerable_thread_specific<RowScratch> scratch_;
  using FedBuffers = std::array<std::vector<float>, 2>;
  tbb::enumerable_thread_specific<FedBuffers> fed_buffers_;
  mutable tbb::enumerable_thread_specific<std::vector<std::uint32_t>> maxima_;
  float contrast_ = 0.0f;
};

}  // namespace

std::unique_ptr<ScaleSpaceBackend> make_cpu_backend() { return std::make_unique<CpuBackend>(); }

}  // namespace kazeslam::scalespace
