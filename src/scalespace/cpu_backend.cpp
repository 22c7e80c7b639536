// The cpu backend: the plan executed as passes over bands of rows. Each pass is a Highway SIMD band
// kernel (cpu_kernels.hpp); the bands are spread over the TBB arena. Every pixel is computed by the
// same instructions whatever the banding, so the output does not depend on the thread count.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <optional>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>
#include <tbb/task_arena.h>

#include "kazeslam/scalespace/stages.hpp"
#include "scalespace/backends.hpp"
#include "scalespace/cpu_kernels.hpp"
#include "scalespace/band_count.hpp"
#include "scalespace/stopwatch.hpp"

namespace kazeslam::scalespace {

namespace {

using stages::Border;

// A Gaussian as cpu::SymmetricKernel's half: the centre weight, then those at distance 1, 2, ...
struct GaussianKernel {
  std::vector<float> half;

  GaussianKernel() = default;
  GaussianKernel(int size, float sigma) {
    const std::vector<float> k = stages::gaussian_kernel(size, sigma);
    half.assign(k.begin() + size / 2, k.end());
  }
  int radius() const { return static_cast<int>(half.size()) - 1; }
  cpu::SymmetricKernel view() const { return {half.data(), radius()}; }
};

// Milliseconds that f() takes.
template <class F>
double timed(const F& f) {
  Stopwatch clock;
  f();
  return clock.lap_ms();
}

// Bands of at least this many pixels: smaller tasks cost more in scheduling than they save.
constexpr int kPixelsPerTask = 16384;

cpu::Plane plane(const cv::Mat1f& m) {
  return {const_cast<float*>(m.ptr<float>()), static_cast<std::ptrdiff_t>(m.step1()), m.cols, m.rows, 0};
}

// The geometry that determines a backend's buffers and kernels.
bool same_geometry(const ScaleSpacePlan& a, const ScaleSpacePlan& b) {
  if (a.width != b.width || a.height != b.height || a.level_count() != b.level_count() ||
      a.base_kernel_size != b.base_kernel_size || a.options.sigma0 != b.options.sigma0) {
    return false;
  }
  for (std::size_t i = 0; i < a.level_count(); ++i) {
    if (a.levels[i].derivative_radius != b.levels[i].derivative_radius) return false;
  }
  return true;
}

class CpuBackend final : public ScaleSpaceBackend {
 public:
  BackendKind kind() const override { return BackendKind::Cpu; }

  using ScaleSpaceBackend::compute;
  void compute(const ScaleSpacePlan& plan, const cv::Mat& input, StageTimes& times,
               const EarlyCandidates& early) override {
    prepare(plan);
    const DetectorOptions& o = plan.options;
    // Each level's response needs only its smoothed image. On a level large enough to keep every thread
    // busy with its own bands it runs in the chain of passes (smoothing, response, FED with its
    // conductances) that leads to the next level. A small level's passes are too short to split, so its
    // response is a task that runs beside the chain, its only parallelism. (Spawned, not enqueued: TBB
    // gives an enqueued task a thread of its own even in a one-thread arena.) The hessian stage time is
    // the sum of the levels' response times, which overlap the other stages.
    // The last of the early levels' responses to finish hands their candidates on, in a task of its own
    // so that the chain goes on meanwhile.
    tbb::task_group responses;
    std::fill(response_ms_.begin(), response_ms_.end(), 0.0);
    const std::size_t early_levels = early.ready ? std::min(early.levels, plan.level_count()) : 0;
    std::atomic<std::size_t> early_pending{early_levels};
    const auto start_response = [&](std::size_t i) {
      const auto run = [&, i] {
        response_ms_[i] = timed([&] { hessian(plan, i); });
        if (i < early_levels && early_pending.fetch_sub(1) == 1) responses.run([&] { early.ready(candidates_); });
      };
      if (response_in_chain_[i]) return run();
      responses.run(run);
    };
    try {
      cv::Mat1f image;
      times.smoothing += timed([&] {
        image = unit_float_input(plan, input, input_);
        filter(image, base_gaussian_, levels_[0].smoothed);
      });
      // After the contrast factor, which sums every thread's scratch: level 0's response as a task beside
      // it (a small image) could add a thread's scratch while that loop reads them (ThreadSanitizer
      // found it, docs/design.md).
      times.contrast += timed([&] { contrast_ = contrast_factor(image, o.contrast_percentile, o.contrast_bins); });
      start_response(0);

      float k = contrast_;
      for (std::size_t i = 1; i < plan.level_count(); ++i) {
        const LevelGeometry& g = plan.levels[i];
        LevelImages& level = levels_[i];
        cv::Mat1f start = levels_[i - 1].evolved;
        times.smoothing += timed([&] {
          if (plan.starts_octave(i)) {
            start = start_(cv::Rect(0, 0, g.width, g.height));
            area_halve(levels_[i - 1].evolved, start);
            k *= 0.75f;
          }
          filter(start, unit_gaussian_, level.smoothed);
        });
        start_response(i);

        // The conductances are computed inside the FED's sweep (cpu::fed_band): counted as diffusion.
        const cpu::Conductivities conductivities{plane(level.smoothed), cpu::kScharr, k, o.diffusivity};
        times.diffusion += timed([&] { diffuse(start, conductivities, plan.fed_steps[i - 1], level.evolved); });
      }
    } catch (...) {
      responses.cancel();
      responses.wait();
      throw;
    }
    responses.wait();
    for (double ms : response_ms_) times.hessian += ms;
  }

  // The candidates were found in compute(), band by band while each band's response was in cache.
  void find_candidates(const ScaleSpacePlan& plan, std::vector<std::vector<Candidate>>& per_level,
                       StageTimes& times) const override {
    times.candidates += timed([&] {
      per_level.resize(plan.level_count());
      for (std::size_t i = 0; i < plan.level_count(); ++i) per_level[i] = candidates_[i];
    });
  }

  const LevelImages& level(std::size_t index) const override { return levels_.at(index); }
  void keep_levels(bool keep) override {
    if (keep != keep_levels_) prepared_.reset();
    keep_levels_ = keep;
  }
  float contrast_factor() const override { return contrast_; }

 private:
  // Per-thread storage behind a cpu::Scratch.
  struct ScratchStorage {
    std::array<std::vector<float>, 3> padded;
    std::vector<const float*> row_pointers;
    std::vector<float> area_row;
    std::vector<float> fed_ring;
    std::vector<float> fed_conductances;
    std::vector<float> fed_conductivities;
    std::vector<int> fed_cursors;
    std::vector<std::uint32_t> maxima;
    std::vector<std::int32_t> bins;
    std::vector<long> histogram;
  };

  // Allocates the buffers and kernels of a plan geometry; a no-op while the geometry, the thread count
  // and keep_levels stay the same.
  void prepare(const ScaleSpacePlan& plan) {
    const int threads = tbb::this_task_arena::max_concurrency();
    if (prepared_ && same_geometry(*prepared_, plan) && prepared_threads_ == threads) return;
    prepared_ = plan;
    prepared_threads_ = threads;
    width_ = plan.width;

    base_gaussian_ = GaussianKernel(plan.base_kernel_size, plan.options.sigma0);
    unit_gaussian_ = GaussianKernel(5, 1.0f);

    max_taps_ = 2 * std::max(base_gaussian_.radius(), unit_gaussian_.radius()) + 1;
    levels_.assign(plan.level_count(), {});
    evolved_storage_.assign(plan.level_count(), {});
    response_in_chain_.assign(plan.level_count(), false);
    shared_.assign(static_cast<std::size_t>(plan.levels.back().octave) + 1, {});
    candidates_.assign(plan.level_count(), {});
    band_candidates_.assign(plan.level_count(), {});
    response_ms_.assign(plan.level_count(), 0.0);
    derivatives_.assign(plan.level_count(), {});
    // A level whose response runs in the chain is done with its smoothed image and its response before
    // the next level starts, and with its evolved image once the next level's diffusion is: such levels
    // take turns in their octave's buffers, so that the working set (16 levels of three 1.2 MB images
    // at 640x480 otherwise) stays in the cache. A level whose response runs beside the chain keeps its own.
    std::size_t octave_begin = 0;
    for (std::size_t i = 0; i < plan.level_count(); ++i) {
      const LevelGeometry& g = plan.levels[i];
      if (plan.starts_octave(i)) octave_begin = i;
      response_in_chain_[i] = response_bands(g) >= 2 * threads;
      if (response_in_chain_[i] && !keep_levels_) {
        SharedImages& shared = shared_[static_cast<std::size_t>(g.octave)];
        if (shared.smoothed.empty()) {
          for (std::size_t turn = 0; turn < 2; ++turn) {
            shared.evolved[turn] = padded_image(shared.evolved_storage[turn], g.width, g.height);
          }
          shared.smoothed.create(g.height, g.width);
          shared.response.create(g.height, g.width);
        }
        levels_[i].evolved = shared.evolved[(i - octave_begin) % 2];
        levels_[i].smoothed = i == 0 ? levels_[0].evolved : shared.smoothed;
        levels_[i].response = shared.response;
      } else {
        levels_[i].evolved = padded_image(evolved_storage_[i], g.width, g.height);
        levels_[i].smoothed = i == 0 ? levels_[0].evolved : cv::Mat1f(g.height, g.width);
        levels_[i].response.create(g.height, g.width);
      }
      const int s = g.derivative_radius;
      const std::vector<float> smooth = stages::derivative_smoothing_kernel(s);
      derivatives_[i] = {s, smooth.front(), smooth[s]};
      max_taps_ = std::max(max_taps_, 4 * s + 1);  // the second derivatives' taps
    }
    zero_row_.assign(static_cast<std::size_t>(plan.width), 0.0f);
    start_ = padded_image(start_storage_, plan.width, plan.height);
    magnitude_.create(plan.height, plan.width);
    smoothed_input_.create(plan.height, plan.width);
  }


  // The calling thread's scratch, grown to the plan's width and kernel sizes on first use.
  cpu::Scratch local_scratch() {
    ScratchStorage& s = scratch_.local();
    // Each padded row's pixel 0 on a 64-byte boundary, like the images' rows, so that the vertical taps'
    // loads and stores do not straddle cache lines.
    const int pad = max_taps_ / 2;
    const int lead = (pad + 15) / 16 * 16;
    const auto padded_size = static_cast<std::size_t>(lead + width_ + pad);
    std::array<float*, 3> padded;
    for (std::size_t i = 0; i < padded.size(); ++i) padded[i] = cpu::aligned_floats(s.padded[i], padded_size) + lead - pad;
    if (s.row_pointers.size() < static_cast<std::size_t>(max_taps_)) s.row_pointers.resize(max_taps_);
    return {{padded[0], padded[1], padded[2]}, pad, s.row_pointers.data()};
  }

  // Calls band_function(y_begin, y_end, scratch) over bands covering [0, rows).
  template <class BandFunction>
  void for_each_band(int rows, int cols, const BandFunction& band_function) {
    const int grain = std::max(1, kPixelsPerTask / std::max(cols, 1));
    tbb::parallel_for(tbb::blocked_range<int>(0, rows, grain), [&](const tbb::blocked_range<int>& band) {
      band_function(band.begin(), band.end(), local_scratch());
    });
  }

  // The Gaussians replicate the border, as AKAZE's.
  void filter(const cv::Mat1f& src, const GaussianKernel& k, cv::Mat1f& dst) {
    for_each_band(src.rows, src.cols, [&](int y0, int y1, const cpu::Scratch& s) {
      cpu::filter_rows(plane(src), k.view(), Border::Replicate, y0, y1, s, plane(dst));
    });
  }

  float contrast_factor(const cv::Mat1f& image, float percentile, int bins) {
    if (image.rows < 3 || image.cols < 3) return stages::kFlatImageContrast;
    filter(image, unit_gaussian_, smoothed_input_);
    // The interior pixels only, as in the reference; max and counts are exact in any order.
    const auto interior = tbb::blocked_range<int>(1, image.rows - 1, std::max(1, kPixelsPerTask / image.cols));
    const float max_magnitude = tbb::parallel_reduce(
        interior, 0.0f,
        [&](const tbb::blocked_range<int>& band, float m) {
          return std::max(m, cpu::magnitude_rows(plane(smoothed_input_), cpu::kScharr,
                                                 band.begin(), band.end(), local_scratch(), plane(magnitude_)));
        },
        [](float a, float b) { return std::max(a, b); });
    if (max_magnitude == 0.0f) return stages::kFlatImageContrast;
    // Each thread counts into a histogram of its own, kept across frames and zeroed as it is summed, so
    // that no frame allocates one (a reduction's copies would).
    tbb::parallel_for(interior, [&](const tbb::blocked_range<int>& band) {
      ScratchStorage& storage = scratch_.local();
      storage.histogram.resize(static_cast<std::size_t>(cpu::kHistogramCopies) * bins, 0);
      storage.bins.resize(image.cols);
      cpu::histogram_rows(plane(magnitude_), band.begin(), band.end(), max_magnitude, bins,
                          storage.histogram.data(), storage.bins.data());
    });
    histogram_.assign(bins, 0);
    for (ScratchStorage& storage : scratch_) {
      std::vector<long>& counts = storage.histogram;
      for (std::size_t i = 0; i < counts.size(); ++i) histogram_[i % histogram_.size()] += counts[i];
      std::fill(counts.begin(), counts.end(), 0);
    }
    return stages::contrast_from_histogram(histogram_, max_magnitude, percentile);
  }

  // Area resampling (an exact 2x2 mean when the sizes halve evenly), vertical taps then horizontal.
  void area_halve(const cv::Mat1f& src, cv::Mat1f& dst) {
    if (src.cols == 2 * dst.cols && src.rows == 2 * dst.rows) {
      return for_each_band(dst.rows, src.cols, [&](int y0, int y1, const cpu::Scratch&) {
        cpu::halve_rows(plane(src), y0, y1, plane(dst));
      });
    }
    const auto x_taps = stages::area_taps(src.cols, dst.cols);
    const auto y_taps = stages::area_taps(src.rows, dst.rows);
    for_each_band(dst.rows, src.cols, [&](int y0, int y1, const cpu::Scratch&) {
      std::vector<float>& mixed = scratch_.local().area_row;
      mixed.resize(src.cols);
      for (int y = y0; y < y1; ++y) {
        std::fill(mixed.begin(), mixed.end(), 0.0f);
        for (const stages::AreaTap& t : y_taps[y]) {
          const float* in = src[t.source];
          for (int x = 0; x < src.cols; ++x) mixed[x] += t.weight * in[x];
        }
        float* out = dst[y];
        for (int x = 0; x < dst.cols; ++x) {
          float sum = 0.0f;
          for (const stages::AreaTap& t : x_taps[x]) sum += t.weight * mixed[t.source];
          out[x] = sum;
        }
      }
    });
  }

  // The FED steps of one level from `start` into `result` (padded images, see padded_image), one
  // cpu::fed_band per band of rows.
  void diffuse(const cv::Mat1f& start, const cpu::Conductivities& conductivities, const std::vector<float>& taus,
               cv::Mat1f& result) {
    const int rows = start.rows;
    const int steps = static_cast<int>(taus.size());
    if (steps == 0) return start.copyTo(result);
    const int bands = fed_band_count(rows, steps, tbb::this_task_arena::max_concurrency());
    const auto stride = static_cast<std::size_t>(cpu::aligned_row_stride(start.cols));
    tbb::parallel_for(0, bands, [&](int band) {
      ScratchStorage& storage = scratch_.local();
      storage.fed_cursors.resize(std::max<std::size_t>(storage.fed_cursors.size(), 2 * steps));
      const cpu::FedScratch scratch{cpu::aligned_floats(storage.fed_ring, 3 * (steps - 1) * stride),
                                    cpu::aligned_floats(storage.fed_conductances, 2 * (steps + 2) * stride),
                                    cpu::aligned_floats(storage.fed_conductivities, 2 * stride), zero_row_.data(),
                                    storage.fed_cursors.data(), local_scratch()};
      cpu::fed_band(plane(start), conductivities, taus.data(), steps, rows * band / bands, rows * (band + 1) / bands,
                    scratch, plane(result));
    });
  }

  // An image whose rows have the FED's pads and alignment (cpu::aligned_row_stride), zero-filled.
  static cv::Mat1f padded_image(std::vector<float>& storage, int width, int height) {
    const std::ptrdiff_t stride = cpu::aligned_row_stride(width);
    storage.clear();
    float* origin = cpu::aligned_floats(storage, static_cast<std::size_t>(stride) * height) + cpu::kRowLead;
    return cv::Mat1f(height, width, origin, static_cast<std::size_t>(stride) * sizeof(float));
  }

  // Bands of the response of a level: enough to keep every thread busy twice over, of at least
  // kPixelsPerTask pixels.
  static int response_bands(const LevelGeometry& g) {
    return std::clamp(g.width * g.height / kPixelsPerTask, 1, 2 * tbb::this_task_arena::max_concurrency());
  }

  // The response of level i and its candidates, band by band.
  void hessian(const ScaleSpacePlan& plan, std::size_t i) {
    const cv::Mat1f& smoothed = levels_[i].smoothed;
    const cv::Mat1f& response = levels_[i].response;
    const int radius = plan.levels[i].derivative_radius;
    const auto s = static_cast<float>(radius);
    const int rows = smoothed.rows;
    const int bands = std::min(rows, response_bands(plan.levels[i]));
    std::vector<std::vector<Candidate>>& band_candidates = band_candidates_[i];
    band_candidates.resize(std::max<std::size_t>(band_candidates.size(), bands));
    tbb::parallel_for(0, bands, [&](int band) {
      const int begin = rows * band / bands;
      const int end = rows * (band + 1) / bands;
      cpu::hessian_rows(plane(smoothed), derivatives_[i], s * s * s * s, begin, end, local_scratch(),
                        plane(response));
      // The band's inner rows have their 3x3 neighbourhoods in the band; its first and last rows wait for
      // the neighbouring bands.
      band_candidates[band].clear();
      append_maxima(plan, i, begin + 1, end - 1, band_candidates[band]);
    });
    std::vector<Candidate>& out = candidates_[i];
    out.clear();
    for (int band = 0; band < bands; ++band) {
      const int begin = rows * band / bands;
      const int end = rows * (band + 1) / bands;
      append_maxima(plan, i, begin, std::min(begin + 1, end), out);
      out.insert(out.end(), band_candidates[band].begin(), band_candidates[band].end());
      if (end - 1 > begin) append_maxima(plan, i, end - 1, end, out);
    }
  }

  // Appends the thresholded 3x3 maxima of rows [y_begin, y_end) of level i's response, inside its border,
  // with their sub-pixel offsets.
  void append_maxima(const ScaleSpacePlan& plan, std::size_t i, int y_begin, int y_end, std::vector<Candidate>& out) {
    const cv::Mat1f& r = levels_[i].response;
    const int border = plan.levels[i].border;
    if (r.cols <= 2 * border) return;  // no column inside the border: the level is at most two borders wide
    std::vector<std::uint32_t>& maxima = scratch_.local().maxima;
    maxima.resize(r.cols);
    for (int y = std::max(y_begin, border); y < std::min(y_end, r.rows - border); ++y) {
      const std::size_t found =
          cpu::local_maxima_row(r[y - 1], r[y], r[y + 1], static_cast<std::size_t>(border),
                                static_cast<std::size_t>(r.cols - border), plan.options.threshold, maxima.data());
      for (std::size_t j = 0; j < found; ++j) {
        const auto x = static_cast<int>(maxima[j]);
        const cv::Point2f offset = stages::subpixel_offset(r, x, y);
        out.push_back({x, y, r(y, x), offset.x, offset.y});
      }
    }
  }

  // The buffers an octave's levels take turns in (see prepare()).
  struct SharedImages {
    std::array<std::vector<float>, 2> evolved_storage;
    std::array<cv::Mat1f, 2> evolved;
    cv::Mat1f smoothed;
    cv::Mat1f response;
  };

  std::optional<ScaleSpacePlan> prepared_;
  int prepared_threads_ = 0;
  bool keep_levels_ = false;
  int width_ = 0;
  int max_taps_ = 1;
  GaussianKernel base_gaussian_;
  GaussianKernel unit_gaussian_;
  std::vector<LevelImages> levels_;
  cv::Mat1f input_;  // the input as floats, where it came as bytes
  std::vector<cpu::DerivativeKernel> derivatives_;
  std::vector<float> zero_row_;
  // The FED reads one pixel beyond each row end of its start image and its result: these images live in
  // zero-initialised storage with the FED's row layout (padded_image; the FED writes only inside).
  std::vector<std::vector<float>> evolved_storage_;
  std::vector<SharedImages> shared_;  // per octave
  std::vector<bool> response_in_chain_;  // per level: its response runs in the chain, not beside it
  std::vector<float> start_storage_;
  cv::Mat1f start_;
  cv::Mat1f magnitude_;
  cv::Mat1f smoothed_input_;
  tbb::enumerable_thread_specific<ScratchStorage> scratch_;
  std::vector<long> histogram_;  // the contrast factor's, summed over the threads
  std::vector<std::vector<Candidate>> candidates_;
  // Per level, the candidates of each response band (the levels' responses run concurrently).
  std::vector<std::vector<std::vector<Candidate>>> band_candidates_;
  std::vector<double> response_ms_;
  float contrast_ = 0.0f;
};

}  // namespace

std::unique_ptr<ScaleSpaceBackend> make_cpu_backend() { return std::make_unique<CpuBackend>(); }

}  // namespace kazeslam::scalespace
