// Highway's foreach_target compiles this file once per instruction set; HWY_DYNAMIC_DISPATCH picks one.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "slam/correlation_kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "slam/correlation_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace kazeslam::slam::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One vector of positions at a time, its sum over every template tap in registers: size^2 loads and
// multiply-adds per vector, nothing stored in between, in four independent sums (consecutive taps go to
// different sums) so that the multiply-adds do not wait for each other's latency. A row whose width is not a multiple of the vector
// ends with one vector overlapping the one before (recomputing a few positions rather than running a
// lane-by-lane tail); rows narrower than the widest vector take the widest that fits.
void Correlate(const float* region, std::size_t region_stride, const float* templ, int size, int rows, int cols,
               float* out, std::size_t out_stride) {
  const auto vector_of_positions = [&](auto d, int y, std::size_t x) {
    auto s0 = hn::Zero(d), s1 = hn::Zero(d), s2 = hn::Zero(d), s3 = hn::Zero(d);
    for (int r = 0; r < size; ++r) {
      const float* source = region + static_cast<std::size_t>(y + r) * region_stride + x;
      const float* weights = templ + static_cast<std::size_t>(r) * size;
      const auto tap = [&](int c, auto sum) { return hn::MulAdd(hn::Set(d, weights[c]), hn::LoadU(d, source + c), sum); };
      int c = 0;
      for (; c + 4 <= size; c += 4) {
        s0 = tap(c, s0);
        s1 = tap(c + 1, s1);
        s2 = tap(c + 2, s2);
        s3 = tap(c + 3, s3);
      }
      for (; c < size; ++c) s0 = tap(c, s0);
    }
    hn::StoreU(hn::Add(hn::Add(s0, s1), hn::Add(s2, s3)), d, out + static_cast<std::size_t>(y) * out_stride + x);
  };
  const auto n = static_cast<std::size_t>(cols);
  // Covers [0, n) with vectors of d when at least one fits.
  const auto cover = [&](auto d, int y) {
    const std::size_t lanes = hn::Lanes(d);
    if (n < lanes) return false;
    std::size_t x = 0;
    for (; x + lanes <= n; x += lanes) vector_of_positions(d, y, x);
    if (x < n) vector_of_positions(d, y, n - lanes);
    return true;
  };
  for (int y = 0; y < rows; ++y) {
    if (cover(hn::ScalableTag<float>(), y) || cover(hn::CappedTag<float, 8>(), y) || cover(hn::CappedTag<float, 4>(), y)) {
      continue;
    }
    cover(hn::CappedTag<float, 1>(), y);
  }
}

void NormaliseScores(float* scores, const float* window_variance, std::size_t count, float template_energy) {
  const hn::ScalableTag<float> full;
  const hn::CappedTag<float, 1> one;
  const auto normalise = [&](auto d, std::size_t i) {
    const auto denominator = hn::Sqrt(hn::Mul(hn::Set(d, template_energy), hn::LoadU(d, window_variance + i)));
    const auto ratio = hn::Div(hn::LoadU(d, scores + i), denominator);
    const auto clamped = hn::Min(hn::Max(ratio, hn::Set(d, -1.0f)), hn::Set(d, 1.0f));
    hn::StoreU(hn::IfThenElseZero(hn::Gt(denominator, hn::Set(d, 1e-6f)), clamped), d, scores + i);
  };
  std::size_t i = 0;
  for (; i + hn::Lanes(full) <= count; i += hn::Lanes(full)) normalise(full, i);
  for (; i < count; ++i) normalise(one, i);
}

}  // namespace kazeslam::slam::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace kazeslam::slam::kernels {

HWY_EXPORT(Correlate);
HWY_EXPORT(NormaliseScores);

void correlate(const float* region, std::size_t region_stride, const float* templ, int size, int rows, int cols,
               float* out, std::size_t out_stride) {
  HWY_DYNAMIC_DISPATCH(Correlate)(region, region_stride, templ, size, rows, cols, out, out_stride);
}

void normalise_scores(float* scores, const float* window_variance, std::size_t count, float template_energy) {
  HWY_DYNAMIC_DISPATCH(NormaliseScores)(scores, window_variance, count, template_energy);
}

}  // namespace kazeslam::slam::kernels
#endif
