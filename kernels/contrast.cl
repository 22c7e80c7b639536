// The contrast factor k (stages::contrast_factor) without a host round trip: gradient magnitudes, their
// maximum, the histogram and its percentile, all on the device; k stays in a one-float buffer that the
// conductivity kernels read. Reductions over columns are made by work-items that each own columns, so
// that nothing needs atomics or barriers.

// |Scharr| of the interior pixels of the sigma-1 Gaussian of the input (their neighbours lie inside the
// image: no margins needed), 0 on the border rows and columns and beyond the width. Those zeros fall into
// bin 0, which the percentile ignores as background, and do not raise the maximum, so the later passes
// can run over whole rows as if they used the interior only.
__kernel void gradient_magnitude(__global const float* smoothed, __global float* magnitude, layout_t g) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  floatv dx, dy;
  scharr_at(smoothed, g, x, y, &dx, &dy);
  const intv column = x + LANES;
  const intv interior = column > 0 && column < g.x - 1 && (intv)(y > 0 && y < g.y - 1);
  store(select((floatv)0.0f, sqrt(dx * dx + dy * dy), interior), magnitude + pixel_offset(g, x, y));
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

// One work-item: the maximum of the column maxima.
__kernel void reduce_maxima(__global const uint* column_max, int count, __global uint* max_bits) {
  uint m = 0;
  for (int i = 0; i < count; ++i) m = max(m, column_max[i]);
  *max_bits = m;
}

// Work-item p counts the columns p, p + groups, ... into its own histogram partial[p * bins ...], with
// bin = int(m * ((bins - 1) / max)) as stages::magnitude_bin (the division is correctly rounded where
// the device supports -cl-fp32-correctly-rounded-divide-sqrt).
__kernel void magnitude_histogram(__global const float* magnitude, layout_t g, __global const uint* max_bits,
                                  int bins, int groups, __global uint* partial) {
  const int p = get_global_id(0);
  if (p >= groups) return;
  __global uint* histogram = partial + (size_t)p * (size_t)bins;
  for (int b = 0; b < bins; ++b) histogram[b] = 0;
  const float max_magnitude = as_float(*max_bits);
  if (max_magnitude == 0.0f) return;
  const float to_bin = (float)(bins - 1) / max_magnitude;
  for (int x = p; x < g.x; x += groups) {
    __global const float* column = magnitude + pixel_offset(g, x, 0);
    for (int y = 0; y < g.y; ++y) ++histogram[(int)(column[y * g.z] * to_bin)];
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
