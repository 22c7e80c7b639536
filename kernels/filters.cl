// Separable Gaussian filters (replicate border) and area resampling.

// The vertical pass of a separable filter with the 2 radius + 1 taps `weights` at the vector (x, y),
// replicate border. stages::separable_filter runs the horizontal taps first; the order changes only the
// rounding.
INLINE floatv vertical_taps(__global const float* src, layout_t g, int x, int y, __constant float* weights,
                            int radius) {
  floatv sum = 0.0f;
  for (int i = -radius; i <= radius; ++i) {
    sum += weights[i + radius] * load(src + pixel_offset(g, x, replicate_index(y + i, g.y)));
  }
  return sum;
}

// The horizontal pass at the vector `centre`, whose row's margins hold its replicated border.
// Unrolled where the radius is known when compiled (gaussian_row_of).
INLINE floatv horizontal_taps(__global const float* centre, __constant float* weights, int radius) {
  floatv sum = 0.0f;
#pragma unroll
  for (int i = -radius; i <= radius; ++i) sum += weights[i + radius] * load(centre + i);
  return sum;
}

__kernel void gaussian_columns(__global const float* src, __global float* dst, layout_t g,
                               __constant float* weights, int radius) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  store(vertical_taps(src, g, x, y, weights, radius), dst + pixel_offset(g, x, y));
}

__kernel void gaussian_rows(__global const float* src, __global float* dst, layout_t g, __constant float* weights,
                            int radius) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  store(horizontal_taps(src + pixel_offset(g, x, y), weights, radius), dst + pixel_offset(g, x, y));
}

// Row y of the Gaussian of src into `out` (pixel 0 of a row), through `vertical`, a row with margins
// for the vertical pass, which stays in the core's cache instead of making an image; the sums in
// vertical_taps' and horizontal_taps' order.
//
// gaussian_row_of is for a radius the compiler knows (gaussian_row's switch), so that both passes'
// tap loops unroll: the vertical pass takes the source rows' addresses once per row and keeps each
// vector's sum in a register, 2 radius + 1 loads and one store per vector (PoCL 3.1 left the loops
// rolled without the pragma, each tap a dependent multiply-add in a loop of its own).
#define GAUSSIAN_ROW_OF_MAX_RADIUS 4
INLINE void gaussian_row_of(__global const float* src, layout_t g, int y, __constant float* weights, const int radius,
                            __global float* vertical, __global float* out) {
  __global const float* rows[2 * GAUSSIAN_ROW_OF_MAX_RADIUS + 1];
  float taps[2 * GAUSSIAN_ROW_OF_MAX_RADIUS + 1];
  for (int i = 0; i <= 2 * radius; ++i) {
    rows[i] = src + pixel_offset(g, 0, replicate_index(y + i - radius, g.y));
    taps[i] = weights[i];
  }
  for (int x = 0; x < g.x; x += VECTOR_WIDTH) {
    floatv sum = 0.0f;
#pragma unroll
    for (int i = 0; i <= 2 * radius; ++i) sum += taps[i] * load(rows[i] + x);
    store(sum, vertical + x);
  }
  extend_row(vertical, g.x, BORDER_REPLICATE, radius);
  for (int x = 0; x < g.x; x += VECTOR_WIDTH) store(horizontal_taps(vertical + x, weights, radius), out + x);
}

// Any radius: the two usual ones (the 5x5 Gaussians and AKAZE's default 9x9 at level 0) through
// gaussian_row_of, the others with the vertical taps one source row at a time, summed into `vertical`:
// no index arithmetic per vector and tap, and the vectors' sums independent of each other.
INLINE void gaussian_row(__global const float* src, layout_t g, int y, __constant float* weights, int radius,
                         __global float* vertical, __global float* out) {
  switch (radius) {
    case 2: gaussian_row_of(src, g, y, weights, 2, vertical, out); return;
    case GAUSSIAN_ROW_OF_MAX_RADIUS:
      gaussian_row_of(src, g, y, weights, GAUSSIAN_ROW_OF_MAX_RADIUS, vertical, out);
      return;
    default: break;
  }
  for (int i = -radius; i <= radius; ++i) {
    __global const float* row = src + pixel_offset(g, 0, replicate_index(y + i, g.y));
    const float weight = weights[i + radius];
    if (i == -radius) {
      for (int x = 0; x < g.x; x += VECTOR_WIDTH) store(0.0f + weight * load(row + x), vertical + x);
    } else {
      for (int x = 0; x < g.x; x += VECTOR_WIDTH) store(load(vertical + x) + weight * load(row + x), vertical + x);
    }
  }
  extend_row(vertical, g.x, BORDER_REPLICATE, radius);
  for (int x = 0; x < g.x; x += VECTOR_WIDTH) store(horizontal_taps(vertical + x, weights, radius), out + x);
}

// The whole Gaussian in one launch for devices whose work-groups run as threads of a CPU, a work-item
// per band of rows (band_rows), the vertical pass in the band's gaussian_scratch_rows rows of `rows` (the
// image's pitch; band_scratch.h). The work-item then fills the margins of dst's rows by `border` as far
// as `reach` (none for 0), so that no extend_rows launches are needed.
__kernel void gaussian_in_bands(__global const float* src, __global float* dst, __global float* rows, layout_t g,
                                __constant float* weights, int radius, int bands, int border, int reach) {
  int y_begin, y_end;
  if (!band_rows(g.y, bands, &y_begin, &y_end)) return;
  __global float* vertical = rows + get_global_id(0) * (size_t)(gaussian_scratch_rows() * g.z) + g.w;
  for (int y = y_begin; y < y_end; ++y) {
    __global float* out = dst + pixel_offset(g, 0, y);
    gaussian_row(src, g, y, weights, radius, vertical, out);
    extend_row(out, g.x, border, reach);
  }
}

// Area resampling when both sizes halve exactly: the 2x2 mean, summed as stages::area_resize sums its
// four taps of weight 1/2 x 1/2.
__kernel void area_halve(__global const float* src, layout_t src_g, __global float* dst, layout_t dst_g) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= dst_g.x || y >= dst_g.y) return;
  __global const float* top = src + pixel_offset(src_g, 2 * x, 2 * y);
  __global const float* bottom = top + src_g.z;
  const floatv top_a = load(top), top_b = load(top + VECTOR_WIDTH);
  const floatv bottom_a = load(bottom), bottom_b = load(bottom + VECTOR_WIDTH);
  const floatv top_even = (floatv)(top_a.even, top_b.even), top_odd = (floatv)(top_a.odd, top_b.odd);
  const floatv bottom_even = (floatv)(bottom_a.even, bottom_b.even);
  const floatv bottom_odd = (floatv)(bottom_a.odd, bottom_b.odd);
  store(0.25f * top_even + 0.25f * top_odd + 0.25f * bottom_even + 0.25f * bottom_odd, dst + pixel_offset(dst_g, x, y));
}

// Area resampling between any sizes (stages::area_resize): out(x, y) = sum over the taps ty of row y and
// tx of column x of (ty.weight * tx.weight) * in(ty.source, tx.source), in that order. `table` holds
// the taps of stages::area_taps as (source, weight bits); the spans (first, count) of output column x
// and row y are table[x_spans + x] and table[y_spans + y]. One pixel per work-item: the taps differ
// from pixel to pixel, and only odd sizes, once per octave, come here.
__kernel void area_resize(__global const float* src, layout_t src_g, __global float* dst, layout_t dst_g,
                          __global const int2* table, int x_spans, int y_spans) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  if (x >= dst_g.x || y >= dst_g.y) return;
  const int2 xs = table[x_spans + x];
  const int2 ys = table[y_spans + y];
  float sum = 0.0f;
  for (int j = ys.x; j < ys.x + ys.y; ++j) {
    const int2 ty = table[j];
    __global const float* row = src + pixel_offset(src_g, 0, ty.x);
    for (int i = xs.x; i < xs.x + xs.y; ++i) {
      const int2 tx = table[i];
      sum += as_float(ty.y) * as_float(tx.y) * row[tx.x];
    }
  }
  dst[pixel_offset(dst_g, x, y)] = sum;
}
