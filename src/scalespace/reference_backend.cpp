// The reference backend: the plan executed stage by stage with the scalar functions of stages.hpp,
// one whole image at a time, in the order of reference.md section 1.
#include "kazeslam/scalespace/stages.hpp"
#include "scalespace/backends.hpp"
#include "scalespace/stopwatch.hpp"

namespace kazeslam::scalespace {

namespace {

class ReferenceBackend final : public ScaleSpaceBackend {
 public:
  BackendKind kind() const override { return BackendKind::Reference; }

  using ScaleSpaceBackend::compute;
  // Finds the candidates only after all levels: never calls early.ready.
  void compute(const ScaleSpacePlan& plan, const cv::Mat& input, StageTimes& times,
               const EarlyCandidates& /*early*/) override {
    const DetectorOptions& o = plan.options;
    levels_.resize(plan.level_count());
    Stopwatch clock;
    const cv::Mat1f image = unit_float_input(plan, input, input_);

    levels_[0].smoothed = stages::gaussian_blur(image, plan.base_kernel_size, o.sigma0);
    levels_[0].evolved = levels_[0].smoothed.clone();
    times.smoothing += clock.lap_ms();

    contrast_ = stages::contrast_factor(image, o.contrast_percentile, o.contrast_bins);
    times.contrast += clock.lap_ms();

    float k = contrast_;
    for (std::size_t i = 1; i < plan.level_count(); ++i) {
      const LevelGeometry& g = plan.levels[i];
      LevelImages& level = levels_[i];
      if (plan.starts_octave(i)) {
        level.evolved = stages::area_resize(levels_[i - 1].evolved, g.width, g.height);
        k *= 0.75f;
      } else {
        level.evolved = levels_[i - 1].evolved.clone();
      }
      level.smoothed = stages::gaussian_blur(level.evolved, 5, 1.0f);
      times.smoothing += clock.lap_ms();

      cv::Mat1f dx, dy;
      stages::scharr(level.smoothed, dx, dy);
      const cv::Mat1f c = stages::conductivity(dx, dy, k, o.diffusivity);
      times.conductivity += clock.lap_ms();

      for (float tau : plan.fed_steps[i - 1]) stages::fed_step(level.evolved, c, tau);
      times.diffusion += clock.lap_ms();
    }

    for (std::size_t i = 0; i < plan.level_count(); ++i) {
      levels_[i].response = stages::hessian_response(levels_[i].smoothed, plan.levels[i].derivative_radius);
    }
    times.hessian += clock.lap_ms();
  }

  void find_candidates(const ScaleSpacePlan& plan, std::vector<std::vector<Candidate>>& per_level,
                       StageTimes& times) const override {
    Stopwatch clock;
    per_level.assign(plan.level_count(), {});
    for (std::size_t i = 0; i < plan.level_count(); ++i) {
      const cv::Mat1f& r = levels_[i].response;
      const int border = plan.levels[i].border;
      for (int y = border; y < r.rows - border; ++y) {
        for (int x = border; x < r.cols - border; ++x) {
          if (!is_candidate(r, x, y, plan.options.threshold)) continue;
          const cv::Point2f offset = stages::subpixel_offset(r, x, y);
          per_level[i].push_back({x, y, r(y, x), offset.x, offset.y});
        }
      }
    }
    times.candidates += clock.lap_ms();
  }

  const LevelImages& level(std::size_t index) const override { return levels_.at(index); }
  float contrast_factor() const override { return contrast_; }

 private:
  static bool is_candidate(const cv::Mat1f& r, int x, int y, float threshold) {
    const float v = r(y, x);
    if (!(v > threshold)) return false;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx != 0 || dy != 0) && !(v > r(y + dy, x + dx))) return false;
      }
    }
    return true;
  }

  std::vector<LevelImages> levels_;
  cv::Mat1f input_;  // the input as floats, where it came as bytes
  float contrast_ = 0.0f;
};

}  // namespace

std::unique_ptr<ScaleSpaceBackend> make_reference_backend() { return std::make_unique<ReferenceBackend>(); }

}  // namespace kazeslam::scalespace
