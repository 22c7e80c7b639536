// Highway's foreach_target compiles this file once per instruction set; HWY_DYNAMIC_DISPATCH picks one.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "scalespace/cpu_kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>

#include "scalespace/cpu_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace kazeslam::scalespace::cpu::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Runs body(d, x) over whole vectors, then over the remaining pixels one lane at a time, so that every
// kernel has a single body for the bulk and the tail.
template <class Body>
HWY_INLINE void for_each_block(std::size_t n, const Body& body) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  std::size_t x = 0;
  for (; x + lanes <= n; x += lanes) body(d, x);
  const hn::CappedTag<float, 1> d1;
  for (; x < n; ++x) body(d1, x);
}

void WeightedSumRows(const float* const* rows, const float* weights, int count, float* out, std::size_t n) {
  for_each_block(n, [&](auto d, std::size_t x) {
    auto sum = hn::Mul(hn::Set(d, weights[0]), hn::LoadU(d, rows[0] + x));
    for (int i = 1; i < count; ++i) sum = hn::MulAdd(hn::Set(d, weights[i]), hn::LoadU(d, rows[i] + x), sum);
    hn::StoreU(sum, d, out + x);
  });
}

void TapRow(const float* padded, const int* offsets, const float* weights, int count, float* out, std::size_t n) {
  for_each_block(n, [&](auto d, std::size_t x) {
    const float* at = padded + x;
    auto sum = hn::Mul(hn::Set(d, weights[0]), hn::LoadU(d, at + offsets[0]));
    for (int i = 1; i < count; ++i) sum = hn::MulAdd(hn::Set(d, weights[i]), hn::LoadU(d, at + offsets[i]), sum);
    hn::StoreU(sum, d, out + x);
  });
}

template <class D, class V>
HWY_INLINE V Conductivity(D d, V ratio, Diffusivity diffusivity) {
  const V one = hn::Set(d, 1.0f);
  switch (diffusivity) {
    case Diffusivity::PeronaMalikG1: return hn::Exp(d, hn::Neg(ratio));
    case Diffusivity::PeronaMalikG2: return hn::Div(one, hn::Add(one, ratio));
    case Diffusivity::Weickert: {
      // exp(-3.315 / ratio^4) underflows to 0 where the ratio is 0, as in the scalar formula.
      const V r2 = hn::Mul(ratio, ratio);
      const V exponent = hn::Div(hn::Set(d, -3.315f), hn::Mul(r2, r2));
      return hn::Sub(one, hn::Exp(d, hn::Max(exponent, hn::Set(d, -200.0f))));
    }
    case Diffusivity::Charbonnier: return hn::Div(one, hn::Sqrt(hn::Add(one, ratio)));
  }
  return one;
}

void ConductivityRow(const float* gx, const float* gy, float k, Diffusivity diffusivity, float* out, std::size_t n) {
  const float inv_k2 = 1.0f / (k * k);
  for_each_block(n, [&](auto d, std::size_t x) {
    const auto vx = hn::LoadU(d, gx + x);
    const auto vy = hn::LoadU(d, gy + x);
    const auto ratio = hn::Mul(hn::MulAdd(vx, vx, hn::Mul(vy, vy)), hn::Set(d, inv_k2));
    hn::StoreU(Conductivity(d, ratio, diffusivity), d, out + x);
  });
}

void MagnitudeRow(const float* gx, const float* gy, float* out, std::size_t n) {
  for_each_block(n, [&](auto d, std::size_t x) {
    const auto vx = hn::LoadU(d, gx + x);
    const auto vy = hn::LoadU(d, gy + x);
    hn::StoreU(hn::Sqrt(hn::MulAdd(vx, vx, hn::Mul(vy, vy))), d, out + x);
  });
}

void FedRow(const float* L_up, const float* L_centre, const float* L_down, const float* c_up, const float* c_centre,
            const float* c_down, float half_tau, float* out, std::size_t n) {
  for_each_block(n, [&](auto d, std::size_t x) {
    const auto L = hn::LoadU(d, L_centre + x);
    const auto c = hn::LoadU(d, c_centre + x);
    const auto flux_to = [&](const float* Ln, const float* cn) {
      return hn::Mul(hn::Add(c, hn::LoadU(d, cn)), hn::Sub(hn::LoadU(d, Ln), L));
    };
    auto flux = flux_to(L_centre + x + 1, c_centre + x + 1);
    flux = hn::Add(flux, flux_to(L_centre + x - 1, c_centre + x - 1));
    flux = hn::Add(flux, flux_to(L_up + x, c_up + x));
    flux = hn::Add(flux, flux_to(L_down + x, c_down + x));
    hn::StoreU(hn::MulAdd(hn::Set(d, half_tau), flux, L), d, out + x);
  });
}

void DeterminantRow(const float* lxx, const float* lyy, const float* lxy, float scale, float* out, std::size_t n) {
  for_each_block(n, [&](auto d, std::size_t x) {
    const auto xy = hn::LoadU(d, lxy + x);
    const auto det = hn::Sub(hn::Mul(hn::LoadU(d, lxx + x), hn::LoadU(d, lyy + x)), hn::Mul(xy, xy));
    hn::StoreU(hn::Mul(det, hn::Set(d, scale)), d, out + x);
  });
}

const char* SimdTarget() { return hwy::TargetName(HWY_TARGET); }

}  // namespace kazeslam::scalespace::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace kazeslam::scalespace::cpu {

HWY_EXPORT(WeightedSumRows);
HWY_EXPORT(TapRow);
HWY_EXPORT(ConductivityRow);
HWY_EXPORT(MagnitudeRow);
HWY_EXPORT(FedRow);
HWY_EXPORT(DeterminantRow);
HWY_EXPORT(SimdTarget);

void weighted_sum_rows(const float* const* rows, const float* weights, int count, float* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(WeightedSumRows)(rows, weights, count, out, n);
}
void tap_row(const float* padded, const int* offsets, const float* weights, int count, float* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(TapRow)(padded, offsets, weights, count, out, n);
}
void conductivity_row(const float* gx, const float* gy, float k, Diffusivity diffusivity, float* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(ConductivityRow)(gx, gy, k, diffusivity, out, n);
}
void magnitude_row(const float* gx, const float* gy, float* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(MagnitudeRow)(gx, gy, out, n);
}
void fed_row(const float* L_up, const float* L_centre, const float* L_down, const float* c_up,
             const float* c_centre, const float* c_down, float half_tau, float* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(FedRow)(L_up, L_centre, L_down, c_up, c_centre, c_down, half_tau, out, n);
}
void determinant_row(const float* lxx, const float* lyy, const float* lxy, float scale, float* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(DeterminantRow)(lxx, lyy, lxy, scale, out, n);
}
const char* simd_target() { return HWY_DYNAMIC_DISPATCH(SimdTarget)(); }

}  // namespace kazeslam::scalespace::cpu
#endif
