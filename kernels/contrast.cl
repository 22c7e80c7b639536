// The contrast factor k (stages::contrast_factor) without a host round trip: gradient magnitudes, their
// maximum, the histogram and its percentile, all on the device; k stays in a one-float buffer that the
// conductivity kernels read. Reductions are made by work-items that each own columns (or, on CPU
// devices, bands of rows), so that nothing needs atomics or barriers.

// |Scharr| of the interior pixels of the sigma-1 Gaussian of the input (their neighbours lie inside the
// image: no margins needed), 0 on the border rows and columns and beyond the width. Those zeros fall into
// bin 0, which the percentile ignores as background, and do not raise the maximum, so the later passes
// can run over whole rows as if they used the interior only.
// magnitude_at computes the lanes at (x, y) from the Gaussian's rows up, row and down (pixel 0).
INLINE floatv magnitude_at(__global const float* up, __global const float* row, __global const float* down, layout_t g,
                           int x, int y) {
  floatv dx, dy;
  scharr_in_rows(up + x, row + x, down + x, &dx, &dy);
  const intv column = x + LANES;
  const intv interior = column > 0 && column < g.x - 1 && (intv)(y > 0 && y < g.y - 1);
  return select((floatv)0.0f, sqrt(dx * dx + dy * dy), interior);
}

__kernel void gradient_magnitude(__global const float* smoothed, __global float* magnitude, layout_t g) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  store(magnitude_at(smoothed + pixel_offset(g, 0, reflect101_index(y - 1, g.y)), smoothed + pixel_offset(g, 0, y),
                     smoothed + pixel_offset(g, 0, reflect101_index(y + 1, g.y)), g, x, y),
        magnitude + pixel_offset(g, x, y));
}

// The Gaussian of the input and the magnitudes in one launch for devices whose work-groups run as
// threads of a CPU, a work-item per band of rows (band_rows), with the maximum of each band's magnitudes
// in band_max[band] (as bits, like column_maxima). The Gaussian's rows live in a ring of three rows
// (rows y - 1, y, y + 1 of magnitude row y, reflected at the borders), the band's rows and one beyond
// each end, which the neighbouring band computes too. `rows` holds gradient_scratch_rows rows of the
// image's pitch per band (band_scratch.h): the Gaussian's vertical pass and the ring.
__kernel void gradient_magnitude_in_bands(__global const float* input, __global float* magnitude,
                                          __global float* rows, layout_t g, __constant float* weights, int radius,
                                          int bands, __global uint* band_max) {
  int y_begin, y_end;
  if (!band_rows(g.y, bands, &y_begin, &y_end)) return;
  __global float* vertical = rows + get_global_id(0) * (size_t)(gradient_scratch_rows() * g.z) + g.w;
  __global float* ring = vertical + g.z;
  uintv m = 0;
  int next = max(0, y_begin - 1);  // the next row of the Gaussian to compute
  for (int y = y_begin; y < y_end; ++y) {
    for (; next <= min(g.y - 1, y + 1); ++next) {
      gaussian_row(input, g, next, weights, radius, vertical, ring + (next % 3) * g.z);
    }
    __global const float* up = ring + (reflect101_index(y - 1, g.y) % 3) * g.z;
    __global const float* row = ring + (y % 3) * g.z;
    __global const float* down = ring + (reflect101_index(y + 1, g.y) % 3) * g.z;
    __global float* out = magnitude + pixel_offset(g, 0, y);
    for (int x = 0; x < g.x; x += VECTOR_WIDTH) {
      const floatv v = magnitude_at(up, row, down, g, x, y);
      store(v, out + x);
      m = max(m, as_uintv(v));
    }
  }
  band_max[get_global_id(0)] = horizontal_max(m);
}

// The largest magnitude of each vector of columns (the lanes beyond the width hold zeros).
// Non-negative floats order like their bit patterns, so the maxima are kept as uints (exact).
__kernel void column_maxima(__global const float* magnitude, layout_t g, __global uint* column_max) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  if (x >= g.x) return;
  __global const float* column = magnitude + pixel_offset(g, x, 0);
  uintv m = 0;
  for (int y = 0; y < g.y; ++y) m = max(m, as_uintv(load(column + y * g.z)));
  column_max[get_global_id(0)] = horizontal_max(m);
}

// One work-item: the maximum of the column (or band) maxima.
__kernel void reduce_maxima(__global const uint* column_max, int count, __global uint* max_bits) {
  uint m = 0;
  for (int i = 0; i < count; ++i) m = max(m, column_max[i]);
  *max_bits = m;
}

// Zeroes a partial histogram; returns the factor to_bin of bin = int(m * to_bin), to_bin = (bins - 1) /
// max, as stages::magnitude_bin (the division is correctly rounded where the device supports
// -cl-fp32-correctly-rounded-divide-sqrt), or 0 when every magnitude is 0 and nothing is to be counted.
INLINE float start_histogram(__global uint* histogram, int bins, __global const uint* max_bits) {
  for (int b = 0; b < bins; ++b) histogram[b] = 0;
  const float max_magnitude = as_float(*max_bits);
  return max_magnitude == 0.0f ? 0.0f : (float)(bins - 1) / max_magnitude;
}

// Work-item p counts the columns p, p + groups, ... into its own histogram partial[p * bins ...].
__kernel void magnitude_histogram(__global const float* magnitude, layout_t g, __global const uint* max_bits,
                                  int bins, int groups, __global uint* partial) {
  const int p = get_global_id(0);
  if (p >= groups) return;
  __global uint* histogram = partial + (size_t)p * (size_t)bins;
  const float to_bin = start_histogram(histogram, bins, max_bits);
  if (to_bin == 0.0f) return;
  for (int x = p; x < g.x; x += groups) {
    __global const float* column = magnitude + pixel_offset(g, x, 0);
    for (int y = 0; y < g.y; ++y) ++histogram[(int)(column[y * g.z] * to_bin)];
  }
}

// The same with a work-item per band of rows (band_rows), for devices whose work-groups run as threads of
// a CPU: the band's rows are read along the rows, where the columns above are read with a row's stride.
__kernel void magnitude_histogram_in_bands(__global const float* magnitude, layout_t g, __global const uint* max_bits,
                                           int bins, int bands, __global uint* partial) {
  int y_begin, y_end;
  if (!band_rows(g.y, bands, &y_begin, &y_end)) return;
  __global uint* histogram = partial + get_global_id(0) * (size_t)bins;
  const float to_bin = start_histogram(histogram, bins, max_bits);
  if (to_bin == 0.0f) return;
  for (int y = y_begin; y < y_end; ++y) {
    __global const float* row = magnitude + pixel_offset(g, 0, y);
    for (int x = 0; x < g.x; ++x) ++histogram[(int)(row[x] * to_bin)];
  }
}

// Work-item b: the count of bin b over all partial histograms.
__kernel void reduce_histogram(__global const uint* partial, int bins, int groups, __global uint* histogram) {
  const int b = get_global_id(0);
  if (b >= bins) return;
  uint sum = 0;
  for (int p = 0; p < groups; ++p) sum += partial[(size_t)p * (size_t)bins + b];
  histogram[b] = sum;
}

// One work-item: stages::contrast_from_histogram. The wanted count floor(foreground * percentile) is
// computed in integers, percentile = mantissa * 2^-shift with a 24-bit mantissa: exactly the double
// product of the reference while foreground * mantissa < 2^53 (images below 2^29 pixels).
__kernel void contrast_from_histogram(__global const uint* histogram, int bins, __global const uint* max_bits,
                                      ulong percentile_mantissa, int percentile_shift, float flat_image_contrast,
                                      __global float* contrast) {
  const float max_magnitude = as_float(*max_bits);
  *contrast = flat_image_contrast;
  if (max_magnitude == 0.0f) return;
  ulong total = 0;
  for (int b = 0; b < bins; ++b) total += histogram[b];
  const ulong foreground = total - histogram[0];
  const ulong wanted = (foreground * percentile_mantissa) >> percentile_shift;
  ulong counted = 0;
  for (int b = 1; b < bins; ++b) {
    if (counted >= wanted) {
      *contrast = max_magnitude * (float)b / (float)bins;
      return;
    }
    counted += histogram[b];
  }
}
