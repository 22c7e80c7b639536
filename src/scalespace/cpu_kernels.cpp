// Highway's foreach_target compiles this file once per instruction set; HWY_DYNAMIC_DISPATCH picks one.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "scalespace/cpu_kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <algorithm>
#include <type_traits>

#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>

#include "scalespace/cpu_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace kazeslam::scalespace::cpu::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lane bodies are generic lambdas; GCC would otherwise call them out of line once per vector.
#if defined(__GNUC__) || defined(__clang__)
#define KAZESLAM_LANE_BODY __attribute__((always_inline))
#else
#define KAZESLAM_LANE_BODY
#endif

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

// Extends a row in place by `pad` pixels on each side following the border rule.
HWY_INLINE void ExtendRow(float* row, int n, int pad, stages::Border border) {
  for (int i = 1; i <= pad; ++i) {
    row[-i] = row[stages::border_index(-i, n, border)];
    row[n - 1 + i] = row[stages::border_index(n - 1 + i, n, border)];
  }
}

// The sum of a symmetric kernel's taps, load(i) giving the pixel at offset i: the pixels at -i and +i are
// added before they are weighted, which moves half of the work from the multiply-add pipes to the adders.
// kRadius > 0 fixes the radius at compile time, so that the tap loop unrolls.
template <int kRadius, class D, class Load>
HWY_INLINE hn::VFromD<D> SymmetricSum(D d, const float* weights, int radius, const Load& load) {
  const int r = kRadius > 0 ? kRadius : radius;
  auto sum = hn::Mul(hn::Set(d, weights[0]), load(0));
  for (int i = 1; i <= r; ++i) sum = hn::MulAdd(hn::Set(d, weights[i]), hn::Add(load(-i), load(i)), sum);
  return sum;
}

// One output row: the vertical taps combine the source rows (pointers to rows -radius .. radius) into
// the padded scratch row `mid`, the horizontal taps run along it. The weights and row pointers are
// copied into locals first, so that the compiler can keep them in registers (it cannot prove that the
// rows written do not alias them).
template <int kRadius>
HWY_INLINE void SymmetricRow(const float* const* rows, SymmetricKernel kernel, float* mid, int pad,
                             stages::Border border, float* out, std::size_t n) {
  constexpr int kLocal = kRadius > 0 ? 2 * kRadius + 1 : 1;
  float local_weights[kLocal];
  const float* local_rows[kLocal];
  const float* weights = kernel.weights;
  const float* const* centre = rows + kernel.radius;
  if constexpr (kRadius > 0) {
    for (int i = 0; i <= kRadius; ++i) local_weights[i] = kernel.weights[i];
    for (int i = 0; i < kLocal; ++i) local_rows[i] = rows[i];
    weights = local_weights;
    centre = local_rows + kRadius;
  }
  for_each_block(n, [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
    const auto load = [&](int i) KAZESLAM_LANE_BODY { return hn::LoadU(d, centre[i] + x); };
    hn::StoreU(SymmetricSum<kRadius>(d, weights, kernel.radius, load), d, mid + x);
  });
  ExtendRow(mid, static_cast<int>(n), pad, border);
  for_each_block(n, [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
    const auto load = [&](int i) KAZESLAM_LANE_BODY { return hn::LoadU(d, mid + x + i); };
    hn::StoreU(SymmetricSum<kRadius>(d, weights, kernel.radius, load), d, out + x);
  });
}

void FilterRows(const Plane& src, const SymmetricKernel& kernel, stages::Border border, int y_begin, int y_end,
                const Scratch& scratch, const Plane& dst) {
  const auto n = static_cast<std::size_t>(src.width);
  float* mid = scratch.padded[0] + scratch.pad;
  for (int y = y_begin; y < y_end; ++y) {
    for (int j = -kernel.radius; j <= kernel.radius; ++j) {
      scratch.row_pointers[j + kernel.radius] = src.row(stages::border_index(y + j, src.height, border));
    }
    float* out = dst.row(y);
    // The radii of AKAZE's 5x5 Gaussian and of the 9x9 one of its default base scale.
    switch (kernel.radius) {
      case 2: SymmetricRow<2>(scratch.row_pointers, kernel, mid, scratch.pad, border, out, n); break;
      case 4: SymmetricRow<4>(scratch.row_pointers, kernel, mid, scratch.pad, border, out, n); break;
      default: SymmetricRow<0>(scratch.row_pointers, kernel, mid, scratch.pad, border, out, n); break;
    }
  }
}

// 1 / v from the hardware estimate and one Newton step: within a few ulp of the division, and several
// times its throughput (a 16-lane division occupies the divider for ~10 cycles).
template <class D, class V>
HWY_INLINE V Reciprocal(D d, V v) {
  const V estimate = hn::ApproximateReciprocal(v);
  return hn::Mul(estimate, hn::NegMulAdd(v, estimate, hn::Set(d, 2.0f)));
}

template <class D, class V>
HWY_INLINE V Conductivity(D d, V ratio, Diffusivity diffusivity) {
  const V one = hn::Set(d, 1.0f);
  switch (diffusivity) {
    case Diffusivity::PeronaMalikG1: return hn::Exp(d, hn::Neg(ratio));
    case Diffusivity::PeronaMalikG2: return Reciprocal(d, hn::Add(one, ratio));
    case Diffusivity::Weickert: {
      // exp(-3.315 / ratio^4) underflows to 0 where the ratio is 0, as in the scalar formula.
      const V r2 = hn::Mul(ratio, ratio);
      const V exponent = hn::Div(hn::Set(d, -3.315f), hn::Mul(r2, r2));
      return hn::Sub(one, hn::Exp(d, hn::Max(exponent, hn::Set(d, -200.0f))));
    }
    case Diffusivity::Charbonnier: return Reciprocal(d, hn::Sqrt(hn::Add(one, ratio)));
  }
  return one;
}

// The taps of a DerivativeKernel: smoothing (edge, centre, edge) and difference (-1, 0, 1), on vectors
// `radius` apart, or along a padded row. The kernel is passed by value down to the loops: held by
// reference, its taps were loaded again for every vector, since the compiler cannot prove that the rows
// the loops write do not alias it.
template <class D, class V>
HWY_INLINE V Smooth(D d, DerivativeKernel k, V before, V at, V after) {
  return hn::MulAdd(hn::Set(d, k.edge), hn::Add(before, after), hn::Mul(hn::Set(d, k.centre), at));
}
template <class D>
HWY_INLINE hn::VFromD<D> SmoothAlong(D d, DerivativeKernel k, const float* row, std::size_t x) {
  return Smooth(d, k, hn::LoadU(d, row + x - k.radius), hn::LoadU(d, row + x), hn::LoadU(d, row + x + k.radius));
}
template <class D>
HWY_INLINE hn::VFromD<D> DifferenceAlong(D d, DerivativeKernel k, const float* row, std::size_t x) {
  return hn::Sub(hn::LoadU(d, row + x + k.radius), hn::LoadU(d, row + x - k.radius));
}

// Row y of an image `rows` tall, mirrored (Reflect101) into it when it lies outside.
HWY_INLINE int MirroredRow(int y, int rows) { return stages::border_index(y, rows, stages::Border::Reflect101); }

// The vertical taps of a row from its rows `before` and `after` (radius away, mirrored) and `at`:
// smoothing into `smoothed`, difference into `differenced`, both rows padded by at least the radius and
// extended into it, sharing the loads of the three rows.
HWY_INLINE void VerticalTaps(const float* before, const float* at, const float* after, DerivativeKernel k,
                             int width, float* smoothed, float* differenced) {
  for_each_block(static_cast<std::size_t>(width), [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
    const auto b = hn::LoadU(d, before + x);
    const auto a = hn::LoadU(d, after + x);
    hn::StoreU(Smooth(d, k, b, hn::LoadU(d, at + x), a), d, smoothed + x);
    hn::StoreU(hn::Sub(a, b), d, differenced + x);
  });
  ExtendRow(smoothed, width, k.radius, stages::Border::Reflect101);
  ExtendRow(differenced, width, k.radius, stages::Border::Reflect101);
}

// Calls op(d, x, dx, dy) along row y of src, with dx = Dx src (smoothing down, difference across) and
// dy = Dy src for the derivative kernel k. Uses the first two padded scratch rows.
template <class Op>
HWY_INLINE void DerivativesRow(const Plane& src, DerivativeKernel k, int y, const Scratch& scratch, const Op& op) {
  float* smoothed = scratch.padded[0] + scratch.pad;
  float* differenced = scratch.padded[1] + scratch.pad;
  VerticalTaps(src.row(MirroredRow(y - k.radius, src.height)), src.row(y),
               src.row(MirroredRow(y + k.radius, src.height)), k, src.width, smoothed, differenced);
  for_each_block(static_cast<std::size_t>(src.width), [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
    op(d, x, DifferenceAlong(d, k, smoothed, x), SmoothAlong(d, k, differenced, x));
  });
}

float MagnitudeRows(const Plane& src, const DerivativeKernel& scharr, int y_begin, int y_end, const Scratch& scratch,
                    const Plane& magnitude) {
  const hn::ScalableTag<float> full;
  auto maximum = hn::Zero(full);
  const auto n = static_cast<std::size_t>(src.width);
  for (int y = y_begin; y < y_end; ++y) {
    float* out = magnitude.row(y);
    DerivativesRow(src, scharr, y, scratch, [&](auto d, std::size_t x, auto gx, auto gy) KAZESLAM_LANE_BODY {
      hn::StoreU(hn::Sqrt(hn::MulAdd(gx, gx, hn::Mul(gy, gy))), d, out + x);
    });
    // The maximum over the interior columns 1 .. n-2, as the contrast factor uses.
    std::size_t x = 1;
    for (; x + hn::Lanes(full) + 1 <= n; x += hn::Lanes(full)) maximum = hn::Max(maximum, hn::LoadU(full, out + x));
    for (; x + 1 < n; ++x) maximum = hn::Max(maximum, hn::Set(full, out[x]));
  }
  return hn::GetLane(hn::MaxOfLanes(full, maximum));
}

void HistogramRows(const Plane& magnitude, int y_begin, int y_end, float max_magnitude, int bins, long* histogram,
                   std::int32_t* bin_row) {
  const auto n = static_cast<std::size_t>(magnitude.width);
  if (n < 3) return;
  // The same float product and truncation as stages::magnitude_bin, lane by lane.
  const float to_bin = static_cast<float>(bins - 1) / max_magnitude;
  for (int y = y_begin; y < y_end; ++y) {
    const float* row = magnitude.row(y) + 1;
    for_each_block(n - 2, [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
      const hn::RebindToSigned<decltype(d)> di;
      hn::StoreU(hn::ConvertTo(di, hn::Mul(hn::LoadU(d, row + x), hn::Set(d, to_bin))), di, bin_row + x);
    });
    std::size_t x = 0;
    for (; x + kHistogramCopies <= n - 2; x += kHistogramCopies) {
      for (int copy = 0; copy < kHistogramCopies; ++copy) ++histogram[copy * bins + bin_row[x + copy]];
    }
    for (; x < n - 2; ++x) ++histogram[bin_row[x]];
  }
}

void HalveRows(const Plane& src, int y_begin, int y_end, const Plane& dst) {
  for (int y = y_begin; y < y_end; ++y) {
    const float* upper = src.row(2 * y);
    const float* lower = src.row(2 * y + 1);
    float* out = dst.row(y);
    for_each_block(static_cast<std::size_t>(dst.width), [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
      decltype(hn::Zero(d)) upper_even, upper_odd, lower_even, lower_odd;
      hn::LoadInterleaved2(d, upper + 2 * x, upper_even, upper_odd);
      hn::LoadInterleaved2(d, lower + 2 * x, lower_even, lower_odd);
      const auto half = hn::Set(d, 0.5f);
      // Vertical pairs first, as the general area resampling does.
      const auto even = hn::Mul(hn::Add(upper_even, lower_even), half);
      const auto odd = hn::Mul(hn::Add(upper_odd, lower_odd), half);
      hn::StoreU(hn::Mul(hn::Add(even, odd), half), d, out + x);
    });
  }
}

// +1 or -1: the slope of the Reflect101 map at coordinate u of a line of n pixels. Mirroring a filtered
// line equals filtering the mirrored line for a symmetric kernel, and its negation for an antisymmetric
// one, where the slope is -1.
HWY_INLINE float MirrorSlope(int u, int n) {
  if (n == 1) return 1.0f;
  const int period = 2 * n - 2;
  const int folded = (u % period + period) % period;
  return folded < n ? 1.0f : -1.0f;
}

// Each second derivative is separable: Lxx = (difference twice across) x (smoothing twice down), Lyy its
// transpose, Lxy = (smoothing then difference) along both. So the vertical taps of all three run in one
// sweep over five source rows into padded rows, and the horizontal taps and the determinant in another,
// instead of two passes through the first derivatives. AKAZE mirrors the first derivatives at the border
// again; composed on the source mirrored once, that is the same wherever the first pass's kernel is
// symmetric, and the first derivative's negation where it is the difference and the mirror's slope is
// -1 (MirrorSlope): Lyy's vertical taps on the rows, and Lxx's and Lxy's horizontal taps on the columns,
// within one radius of the border.
void HessianRows(const Plane& smoothed, const DerivativeKernel& kernel, float scale, int y_begin, int y_end,
                 const Scratch& scratch, const Plane& det) {
  const DerivativeKernel k = kernel;  // a local, kept in registers (see Smooth)
  const int r = k.radius;
  const int width = smoothed.width;
  const int height = smoothed.height;
  // The taps of the smoothing applied twice, 0, r and 2r pixels from the centre.
  const float twice_centre = k.centre * k.centre + 2.0f * k.edge * k.edge;
  const float twice_near = 2.0f * k.edge * k.centre;
  const float twice_far = k.edge * k.edge;
  const auto smooth_twice = [&](auto d, auto centre, auto near_pair, auto far_pair) KAZESLAM_LANE_BODY {
    return hn::MulAdd(hn::Set(d, twice_far), far_pair,
                      hn::MulAdd(hn::Set(d, twice_near), near_pair, hn::Mul(hn::Set(d, twice_centre), centre)));
  };
  // The difference applied twice, from the differences towards the far taps (2r away) and the centre,
  // with the slopes of the mirror at the first differences' positions.
  const auto difference_twice = [](auto d, auto far_after, auto centre, auto far_before, float slope_after,
                                   float slope_before) KAZESLAM_LANE_BODY {
    if (slope_after > 0.0f && slope_before > 0.0f) {
      return hn::MulAdd(hn::Set(d, -2.0f), centre, hn::Add(far_after, far_before));
    }
    return hn::Sub(hn::Mul(hn::Set(d, slope_after), hn::Sub(far_after, centre)),
                   hn::Mul(hn::Set(d, slope_before), hn::Sub(centre, far_before)));
  };
  // Smoothing, then the difference (taps -e, -c, 0, c, e), with the same slopes.
  const auto smooth_then_difference = [&](auto d, auto far_after, auto near_after, auto centre, auto near_before,
                                          auto far_before, float slope_after,
                                          float slope_before) KAZESLAM_LANE_BODY {
    const auto near = hn::Mul(hn::Set(d, k.centre), hn::Sub(near_after, near_before));
    if (slope_after > 0.0f && slope_before > 0.0f) {
      return hn::MulAdd(hn::Set(d, k.edge), hn::Sub(far_after, far_before), near);
    }
    const auto after = hn::Mul(hn::Set(d, slope_after * k.edge), hn::Sub(far_after, centre));
    const auto before = hn::Mul(hn::Set(d, slope_before * k.edge), hn::Sub(centre, far_before));
    return hn::Add(hn::Add(after, before), near);
  };

  float* lxx_down = scratch.padded[0] + scratch.pad;
  float* lyy_down = scratch.padded[1] + scratch.pad;
  float* lxy_down = scratch.padded[2] + scratch.pad;
  // Row y of the determinant from the padded rows, over columns [x_begin, x_begin + count) with the
  // mirror's slopes of their first differences.
  const auto determinant = [&](float* out, std::size_t x_begin, std::size_t count, float slope_after,
                               float slope_before) KAZESLAM_LANE_BODY {
    for_each_block(count, [&](auto d, std::size_t offset) KAZESLAM_LANE_BODY {
      const auto x = static_cast<std::ptrdiff_t>(x_begin + offset);
      const auto at = [&](const float* row, int shift) KAZESLAM_LANE_BODY { return hn::LoadU(d, row + x + shift); };
      const auto xx = difference_twice(d, at(lxx_down, 2 * r), at(lxx_down, 0), at(lxx_down, -2 * r), slope_after,
                                       slope_before);
      const auto yy = smooth_twice(d, at(lyy_down, 0), hn::Add(at(lyy_down, -r), at(lyy_down, r)),
                                   hn::Add(at(lyy_down, -2 * r), at(lyy_down, 2 * r)));
      const auto xy = smooth_then_difference(d, at(lxy_down, 2 * r), at(lxy_down, r), at(lxy_down, 0),
                                             at(lxy_down, -r), at(lxy_down, -2 * r), slope_after, slope_before);
      hn::StoreU(hn::Mul(hn::Sub(hn::Mul(xx, yy), hn::Mul(xy, xy)), hn::Set(d, scale)), d, out + x);
    });
  };

  for (int y = y_begin; y < y_end; ++y) {
    const float* far_up = smoothed.row(MirroredRow(y - 2 * r, height));
    const float* near_up = smoothed.row(MirroredRow(y - r, height));
    const float* centre = smoothed.row(y);
    const float* near_down = smoothed.row(MirroredRow(y + r, height));
    const float* far_down = smoothed.row(MirroredRow(y + 2 * r, height));
    const float slope_down = MirrorSlope(y + r, height);
    const float slope_up = MirrorSlope(y - r, height);
    for_each_block(static_cast<std::size_t>(width), [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
      const auto c = hn::LoadU(d, centre + x);
      const auto fu = hn::LoadU(d, far_up + x);
      const auto nu = hn::LoadU(d, near_up + x);
      const auto nd = hn::LoadU(d, near_down + x);
      const auto fd = hn::LoadU(d, far_down + x);
      hn::StoreU(smooth_twice(d, c, hn::Add(nu, nd), hn::Add(fu, fd)), d, lxx_down + x);
      hn::StoreU(difference_twice(d, fd, c, fu, slope_down, slope_up), d, lyy_down + x);
      // Lxy's vertical taps smooth first: symmetric, so no slopes.
      hn::StoreU(smooth_then_difference(d, fd, nd, c, nu, fu, 1.0f, 1.0f), d, lxy_down + x);
    });
    for (float* row : {lxx_down, lyy_down, lxy_down}) ExtendRow(row, width, 2 * r, stages::Border::Reflect101);
    // The columns within one radius of the border one at a time with their slopes, the others as vectors.
    float* out = det.row(y);
    const int inner_begin = std::min(r, width);
    const int inner_end = std::max(width - r, inner_begin);
    const auto edge_column = [&](int x) {
      determinant(out, static_cast<std::size_t>(x), 1, MirrorSlope(x + r, width), MirrorSlope(x - r, width));
    };
    for (int x = 0; x < inner_begin; ++x) edge_column(x);
    for (int x = inner_end; x < width; ++x) edge_column(x);
    determinant(out, static_cast<std::size_t>(inner_begin), static_cast<std::size_t>(inner_end - inner_begin), 1.0f,
                1.0f);
  }
}

// Row y's conductances from the conductivities c of rows y and y+1 (`c_below` null on the last row):
// `across` between x and x+1, `down` between y and y+1, (c_i + c_j) / 2, and 0 across the borders
// (`across` written at x = -1 too, which the FED reads at x = 0).
HWY_INLINE void ConductanceRow(const float* c, const float* c_below, std::size_t n, float* across, float* down) {
  const auto half = [](auto d, auto a, auto b) KAZESLAM_LANE_BODY { return hn::Mul(hn::Set(d, 0.5f), hn::Add(a, b)); };
  if (n > 1) {
    for_each_block(n - 1, [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
      hn::StoreU(half(d, hn::LoadU(d, c + x), hn::LoadU(d, c + x + 1)), d, across + x);
    });
  }
  across[-1] = 0.0f;
  across[n - 1] = 0.0f;
  if (c_below == nullptr) return std::fill(down, down + n, 0.0f);
  for_each_block(n, [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
    hn::StoreU(half(d, hn::LoadU(d, c + x), hn::LoadU(d, c_below + x)), d, down + x);
  });
}

// One FED step of one row in conductance form (see fed_band); `up`, `below` and `d_up` are the clamped
// neighbours the caller chose.
HWY_INLINE void FedRow(const float* centre, const float* up, const float* below, const float* a, const float* d_up,
                       const float* d_down, float tau, std::size_t n, float* result) {
  for_each_block(n, [&](auto d, std::size_t x) KAZESLAM_LANE_BODY {
    const auto v = hn::LoadU(d, centre + x);
    const auto right = hn::Mul(hn::LoadU(d, a + x), hn::Sub(hn::LoadU(d, centre + x + 1), v));
    const auto left = hn::Mul(hn::LoadU(d, a + x - 1), hn::Sub(v, hn::LoadU(d, centre + x - 1)));
    const auto south = hn::Mul(hn::LoadU(d, d_down + x), hn::Sub(hn::LoadU(d, below + x), v));
    const auto north = hn::Mul(hn::LoadU(d, d_up + x), hn::Sub(v, hn::LoadU(d, up + x)));
    const auto flux = hn::Add(hn::Sub(right, left), hn::Sub(south, north));
    hn::StoreU(hn::MulAdd(hn::Set(d, tau), flux, v), d, result + x);
  });
}

void FedBand(const Plane& start, const Conductivities& conductivities, const float* taus, int steps, int y_begin,
             int y_end, const FedScratch& scratch, const Plane& result) {
  const int rows = start.height;
  const auto n = static_cast<std::size_t>(start.width);
  const std::ptrdiff_t stride = aligned_row_stride(start.width);
  // Row y of the image after `step` steps (0: the start image): steps in between live in rings of three
  // rows, which is all the wavefront below keeps of them.
  const auto row_after = [&](int step, int y) -> float* {
    if (step == 0) return start.row(y);
    if (step == steps) return result.row(y);
    return scratch.ring + ((step - 1) * 3 + y % 3) * stride + kRowLead;
  };
  // The conductances of the rows the steps are at (step j trails the first step by j - 1 rows and reads
  // the row above it) live in a ring of steps + 2 rows each, computed as the first step reaches them, so
  // that they never go to memory; the conductivities of two rows alternate in two more.
  const int conductance_rows = steps + 2;
  const auto across = [&](int y) { return scratch.conductances + (y % conductance_rows) * stride + kRowLead; };
  const auto down = [&](int y) { return scratch.conductances + (conductance_rows + y % conductance_rows) * stride + kRowLead; };
  const auto conductivity = [&](int y) { return scratch.conductivities + (y % 2) * stride; };
  const Plane& smoothed = conductivities.smoothed;
  const float inv_k2 = 1.0f / (conductivities.k * conductivities.k);
  // The diffusivity is a compile-time constant of each row's loop: read per vector, its switch cost
  // about as much as g() itself.
  const auto compute_conductivity = [&](int y) {
    float* out = conductivity(y);
    const auto row_with = [&](auto diffusivity) {
      DerivativesRow(smoothed, conductivities.scharr, y, scratch.derivatives,
                     [&](auto d, std::size_t x, auto gx, auto gy) KAZESLAM_LANE_BODY {
                       const auto ratio = hn::Mul(hn::MulAdd(gx, gx, hn::Mul(gy, gy)), hn::Set(d, inv_k2));
                       hn::StoreU(Conductivity(d, ratio, diffusivity()), d, out + x);
                     });
    };
    using D = Diffusivity;
    switch (conductivities.diffusivity) {
      case D::PeronaMalikG1: return row_with(std::integral_constant<D, D::PeronaMalikG1>{});
      case D::PeronaMalikG2: return row_with(std::integral_constant<D, D::PeronaMalikG2>{});
      case D::Weickert: return row_with(std::integral_constant<D, D::Weickert>{});
      case D::Charbonnier: return row_with(std::integral_constant<D, D::Charbonnier>{});
    }
  };

  // Step j computes rows [first[j], end[j]): the band's rows plus, for the later steps' needs, one row
  // more per remaining step on each side that is not the image border.
  int* next = scratch.cursors - 1;  // next[j]: the next row of step j = 1 .. steps
  int* end = next + steps;
  for (int j = 1; j <= steps; ++j) {
    next[j] = std::max(0, y_begin - (steps - j));
    end[j] = std::min(rows, y_end + (steps - j));
  }
  int next_conductance = std::max(next[1] - 1, 0);
  compute_conductivity(next_conductance);
  const auto conductances_until = [&](int y_last) {
    for (; next_conductance <= y_last; ++next_conductance) {
      const int y = next_conductance;
      const bool last_row = y + 1 == rows;
      if (!last_row) compute_conductivity(y + 1);
      ConductanceRow(conductivity(y), last_row ? nullptr : conductivity(y + 1), n, across(y), down(y));
    }
  };
  // Each pass advances every step by at most one row, step j only once step j-1 has the row below it:
  // step j then trails step j-1 by one or two rows, so three rows per ring suffice.
  while (next[steps] < end[steps]) {
    for (int j = 1; j <= steps; ++j) {
      const int y = next[j];
      if (y == end[j]) continue;
      const int y_below = std::min(y + 1, rows - 1);
      if (j > 1 && next[j - 1] <= y_below) continue;
      if (j == 1) conductances_until(y);
      FedRow(row_after(j - 1, y), row_after(j - 1, std::max(y - 1, 0)), row_after(j - 1, y_below), across(y),
             y > 0 ? down(y - 1) : scratch.zero_row, down(y), taus[j - 1], n, row_after(j, y));
      ++next[j];
    }
  }
}

std::size_t LocalMaximaRow(const float* up, const float* row, const float* down, std::size_t begin, std::size_t end,
                           float threshold, std::uint32_t* out) {
  std::size_t count = 0;
  for_each_block(end - begin, [&](auto d, std::size_t offset) KAZESLAM_LANE_BODY {
    const std::size_t x = begin + offset;
    const auto v = hn::LoadU(d, row + x);
    // Strictly above all 8 neighbours is strictly above their maximum, which takes half the operations.
    // No early exit below the threshold: which vectors have a lane above it follows the image's texture,
    // so that branch was mispredicted about as often as taken, and cost more than the loads it saved.
    auto neighbours = hn::Max(hn::LoadU(d, row + x - 1), hn::LoadU(d, row + x + 1));
    for (const float* r : {up, down}) {
      const auto three = hn::Max(hn::LoadU(d, r + x), hn::Max(hn::LoadU(d, r + x - 1), hn::LoadU(d, r + x + 1)));
      neighbours = hn::Max(neighbours, three);
    }
    const auto is_max = hn::Gt(v, hn::Max(neighbours, hn::Set(d, threshold)));
    if (hn::AllFalse(d, is_max)) return;
    std::uint8_t bits[HWY_MAX_BYTES / sizeof(float) / 8 + 8];
    hn::StoreMaskBits(d, is_max, bits);
    for (std::size_t lane = 0; lane < hn::Lanes(d); ++lane) {
      if (bits[lane / 8] >> (lane % 8) & 1) out[count++] = static_cast<std::uint32_t>(x + lane);
    }
  });
  return count;
}

const char* SimdTarget() { return hwy::TargetName(HWY_TARGET); }

}  // namespace kazeslam::scalespace::cpu::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace kazeslam::scalespace::cpu {

HWY_EXPORT(FilterRows);
HWY_EXPORT(MagnitudeRows);
HWY_EXPORT(HistogramRows);
HWY_EXPORT(HalveRows);
HWY_EXPORT(HessianRows);
HWY_EXPORT(FedBand);
HWY_EXPORT(LocalMaximaRow);
HWY_EXPORT(SimdTarget);

void filter_rows(const Plane& src, const SymmetricKernel& kernel, stages::Border border, int y_begin, int y_end,
                 const Scratch& scratch, const Plane& dst) {
  HWY_DYNAMIC_DISPATCH(FilterRows)(src, kernel, border, y_begin, y_end, scratch, dst);
}
float magnitude_rows(const Plane& src, const DerivativeKernel& scharr, int y_begin, int y_end, const Scratch& scratch,
                     const Plane& magnitude) {
  return HWY_DYNAMIC_DISPATCH(MagnitudeRows)(src, scharr, y_begin, y_end, scratch, magnitude);
}
void histogram_rows(const Plane& magnitude, int y_begin, int y_end, float max_magnitude, int bins, long* histogram,
                    std::int32_t* bin_row) {
  HWY_DYNAMIC_DISPATCH(HistogramRows)(magnitude, y_begin, y_end, max_magnitude, bins, histogram, bin_row);
}
void halve_rows(const Plane& src, int y_begin, int y_end, const Plane& dst) {
  HWY_DYNAMIC_DISPATCH(HalveRows)(src, y_begin, y_end, dst);
}
void hessian_rows(const Plane& smoothed, const DerivativeKernel& kernel, float scale, int y_begin, int y_end,
                  const Scratch& scratch, const Plane& det) {
  HWY_DYNAMIC_DISPATCH(HessianRows)(smoothed, kernel, scale, y_begin, y_end, scratch, det);
}
void fed_band(const Plane& start, const Conductivities& conductivities, const float* taus, int steps, int y_begin,
              int y_end, const FedScratch& scratch, const Plane& result) {
  HWY_DYNAMIC_DISPATCH(FedBand)(start, conductivities, taus, steps, y_begin, y_end, scratch, result);
}
std::size_t local_maxima_row(const float* up, const float* row, const float* down, std::size_t begin,
                             std::size_t end, float threshold, std::uint32_t* out) {
  return HWY_DYNAMIC_DISPATCH(LocalMaximaRow)(up, row, down, begin, end, threshold, out);
}
const char* simd_target() { return HWY_DYNAMIC_DISPATCH(SimdTarget)(); }

}  // namespace kazeslam::scalespace::cpu
#endif
