// The nonlinear diffusion: conductivity of each level and the explicit FED steps.

// Values of the `diffusivity` argument (the host maps kazeslam::scalespace::Diffusivity to them).
#define DIFFUSIVITY_G1 0
#define DIFFUSIVITY_G2 1
#define DIFFUSIVITY_WEICKERT 2
#define DIFFUSIVITY_CHARBONNIER 3

// stages::conductivity, with the ratio |grad|^2 / k^2 as a product by inverse_k2 = 1 / k^2 (as the cpu
// backend computes it: one division per vector fewer, a difference of at most an ulp in the ratio).
INLINE floatv conductivity_of(floatv gradient_squared, float inverse_k2, int diffusivity) {
  const floatv ratio = gradient_squared * inverse_k2;
  switch (diffusivity) {
    case DIFFUSIVITY_G1: return exp(-ratio);
    case DIFFUSIVITY_WEICKERT: return 1.0f - exp(-3.315f / (ratio * ratio * ratio * ratio));
    case DIFFUSIVITY_CHARBONNIER: return 1.0f / sqrt(1.0f + ratio);
    default: return 1.0f / (1.0f + ratio);
  }
}

// 1 / k^2 for the contrast factor k of an octave: the image's times 0.75 per octave, multiplied once
// per octave as the reference does.
INLINE float inverse_k2(__global const float* contrast, int octave) {
  float k = *contrast;
  for (int o = 0; o < octave; ++o) k *= 0.75f;
  return 1.0f / (k * k);
}

// c = g(|Scharr(smoothed)|^2 / k^2) of the vector at `row` into `out`, with the same columns of the
// smoothed rows above and below (reflected at the borders) at `up` and `down`. The margins of the rows
// hold their reflected borders.
INLINE void conductivity_in_rows(__global const float* up, __global const float* row, __global const float* down,
                                 float inverse_k2, int diffusivity, __global float* out) {
  floatv dx, dy;
  scharr_in_rows(up, row, down, &dx, &dy);
  store(conductivity_of(dx * dx + dy * dy, inverse_k2, diffusivity), out);
}

INLINE void conductivity_row_of(__global const float* up, __global const float* row, __global const float* down,
                                int width, float inverse_k2, int diffusivity, __global float* out) {
  for (int x = 0; x < width; x += VECTOR_WIDTH) {
    conductivity_in_rows(up + x, row + x, down + x, inverse_k2, diffusivity, out + x);
  }
}

// A row of conductivities (pixel 0 of the rows), with a loop of its own per diffusivity rather than the
// switch read per vector (PoCL left it in the loop; on the cpu backend it cost about as much as g()).
INLINE void conductivity_row(__global const float* up, __global const float* row, __global const float* down,
                             int width, float inverse_k2, int diffusivity, __global float* out) {
  switch (diffusivity) {
    case DIFFUSIVITY_G1: conductivity_row_of(up, row, down, width, inverse_k2, DIFFUSIVITY_G1, out); break;
    case DIFFUSIVITY_WEICKERT: conductivity_row_of(up, row, down, width, inverse_k2, DIFFUSIVITY_WEICKERT, out); break;
    case DIFFUSIVITY_CHARBONNIER:
      conductivity_row_of(up, row, down, width, inverse_k2, DIFFUSIVITY_CHARBONNIER, out);
      break;
    default: conductivity_row_of(up, row, down, width, inverse_k2, DIFFUSIVITY_G2, out); break;
  }
}

// The conductivity image of a level.
__kernel void conductivity(__global const float* smoothed, __global float* c, layout_t g,
                           __global const float* contrast, int octave, int diffusivity) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  conductivity_in_rows(smoothed + pixel_offset(g, x, reflect101_index(y - 1, g.y)), smoothed + pixel_offset(g, x, y),
                       smoothed + pixel_offset(g, x, reflect101_index(y + 1, g.y)), inverse_k2(contrast, octave),
                       diffusivity, c + pixel_offset(g, x, y));
}

// One explicit step (stages::fed_step) of the lanes v at columns x .. x + VECTOR_WIDTH - 1 of a row
// `width` pixels wide: v + tau/2 * the sum over the 4 neighbours j inside the image of (c_i + c_j)(L_j -
// L_i), no flux across the border, summed in the reference's order. The neighbours' values and
// conductivities come in as vectors of the same lanes one column to the right and left and one row below
// and above; those beyond the left and right borders are discarded by the lane masks, those beyond the
// top and bottom (read from wherever the caller likes) by has_up and has_down. `masked` false promises
// that every lane has both its left and right neighbours in the row. The band, whole-image and tile
// kernels all step through this function, so that their results are the same bits.
INLINE floatv fed_step_value(floatv v, floatv ci, floatv right_value, floatv right_c, floatv left_value,
                             floatv left_c, floatv down_value, floatv down_c, floatv up_value, floatv up_c,
                             bool has_up, bool has_down, int x, int width, float half_tau, bool masked) {
  const floatv right = (ci + right_c) * (right_value - v);
  const floatv left = (ci + left_c) * (left_value - v);
  floatv flux;
  if (masked) {
    const intv column = x + LANES;
    const floatv zero = 0.0f;
    flux = select(zero, right, column + 1 < width);
    flux += select(zero, left, column > 0);
  } else {
    flux = right;
    flux += left;
  }
  if (has_down) flux += (ci + down_c) * (down_value - v);
  if (has_up) flux += (ci + up_c) * (up_value - v);
  return v + half_tau * flux;
}

// fed_step_value of the vector at column x of a row (`row`, conductivities `c_row`) into `out`; `up` and
// `down` (and their conductivities) are the rows above and below, read only where has_up and has_down
// say they exist; the neighbours beyond the left and right borders are read from the row margins.
INLINE void fed_step_in_row(__global const float* up, __global const float* row, __global const float* down,
                            __global const float* c_up, __global const float* c_row, __global const float* c_down,
                            bool has_up, bool has_down, __global float* out, int x, int width, float half_tau,
                            bool masked) {
  const floatv zero = 0.0f;
  store(fed_step_value(load(row + x), load(c_row + x), load(row + x + 1), load(c_row + x + 1), load(row + x - 1),
                       load(c_row + x - 1), has_down ? load(down + x) : zero, has_down ? load(c_down + x) : zero,
                       has_up ? load(up + x) : zero, has_up ? load(c_up + x) : zero, has_up, has_down, x, width,
                       half_tau, masked),
        out + x);
}

// fed_step_in_row at pixel (x, y) of images of layout g.
INLINE void fed_step_at(__global const float* src, __global float* dst, __global const float* c, layout_t g, int x,
                        int y, float half_tau) {
  const int up = pixel_offset(g, 0, max(y - 1, 0));
  const int row = pixel_offset(g, 0, y);
  const int down = pixel_offset(g, 0, min(y + 1, g.y - 1));
  fed_step_in_row(src + up, src + row, src + down, c + up, c + row, c + down, y > 0, y + 1 < g.y, dst + row, x, g.x,
                  half_tau, true);
}

INLINE void fed_step_row_with(__global const float* up, __global const float* row, __global const float* down,
                              __global const float* c_up, __global const float* c_row, __global const float* c_down,
                              bool has_up, bool has_down, __global float* out, int width, float half_tau) {
  fed_step_in_row(up, row, down, c_up, c_row, c_down, has_up, has_down, out, 0, width, half_tau, true);
  int x = VECTOR_WIDTH;
  for (; x + VECTOR_WIDTH < width; x += VECTOR_WIDTH) {
    fed_step_in_row(up, row, down, c_up, c_row, c_down, has_up, has_down, out, x, width, half_tau, false);
  }
  for (; x < width; x += VECTOR_WIDTH) {
    fed_step_in_row(up, row, down, c_up, c_row, c_down, has_up, has_down, out, x, width, half_tau, true);
  }
}

// fed_step_in_row over a row (pixel 0 of the rows): the vectors between the first and the last, whose
// lanes all have their left and right neighbours, without the masks, and the rows inside the image,
// which have both vertical neighbours, with a loop of their own, so that the compiler drops the tests.
INLINE void fed_step_row(__global const float* up, __global const float* row, __global const float* down,
                         __global const float* c_up, __global const float* c_row, __global const float* c_down,
                         bool has_up, bool has_down, __global float* out, int width, float half_tau) {
  if (has_up && has_down) {
    fed_step_row_with(up, row, down, c_up, c_row, c_down, true, true, out, width, half_tau);
  } else {
    fed_step_row_with(up, row, down, c_up, c_row, c_down, has_up, has_down, out, width, half_tau);
  }
}

// Every step of a level small enough for one work-group, in one launch: the work-items sweep the image
// once per step, with a barrier between steps. On small levels a launch costs more than a step's work,
// and the deepest octave has most of the steps. Step j reads the image step j - 1 wrote (`start` for
// the first) and writes `result` or `scratch`, alternating so that the last step writes `result`;
// tau_j / 2 is half_taus[first + j].
__kernel void fed_steps_in_one_group(__global const float* start, __global float* result, __global float* scratch,
                                     __global const float* c, layout_t g, __constant float* half_taus, int first,
                                     int steps) {
  const int x0 = get_local_id(0) * VECTOR_WIDTH;
  const int x_stride = get_local_size(0) * VECTOR_WIDTH;
  for (int j = 0; j < steps; ++j) {
    __global const float* src = j == 0 ? start : (steps - j) % 2 == 0 ? result : scratch;
    __global float* dst = (steps - 1 - j) % 2 == 0 ? result : scratch;
    for (int y = get_local_id(1); y < g.y; y += get_local_size(1)) {
      for (int x = x0; x < g.x; x += x_stride) fed_step_at(src, dst, c, g, x, y, half_taus[first + j]);
    }
    barrier(CLK_GLOBAL_MEM_FENCE);
  }
}

// `steps` FED steps in one launch for devices with fast local memory (GPUs): each work-group copies its
// tile of `tile_rows` rows and get_local_size(0) vectors of columns, with `steps` rows and
// ceil(steps / VECTOR_WIDTH) vectors beyond it on each side, and its conductivities into local memory,
// steps there with a barrier after each step, and writes the tile back. A step's value is wrong only
// where it read a neighbour that was: one more row and column in from the copied region's edge each step,
// so after the last step the tile itself is right (the region's own edges are never stepped). `a`, `b`
// and `c_local` hold the region, each (tile_rows + 2 steps) rows of `local_pitch` floats, where
// local_pitch = (get_local_size(0) + 2 ceil(steps / VECTOR_WIDTH)) VECTOR_WIDTH + 2 VECTOR_WIDTH: one
// vector of padding on either side for the neighbours of the region's first and last columns. tau_j / 2
// is half_taus[first + j].
__kernel void fed_steps_in_tiles(__global const float* src, __global float* dst, __global const float* c, layout_t g,
                                 __constant float* half_taus, int first, int steps, int tile_rows, __local float* a,
                                 __local float* b, __local float* c_local) {
  const int halo_vectors = (steps + VECTOR_WIDTH - 1) / VECTOR_WIDTH;
  const int region_vectors = (int)get_local_size(0) + 2 * halo_vectors;
  const int region_rows = tile_rows + 2 * steps;
  const int local_pitch = (region_vectors + 2) * VECTOR_WIDTH;
  const int x0 = ((int)(get_group_id(0) * get_local_size(0)) - halo_vectors) * VECTOR_WIDTH;
  const int y0 = (int)get_group_id(1) * tile_rows - steps;
  const int item = (int)(get_local_id(1) * get_local_size(0) + get_local_id(0));
  const int items = (int)(get_local_size(0) * get_local_size(1));
  const int region = region_vectors * region_rows;
  // Region vector i is at column x0 + VECTOR_WIDTH (i % region_vectors) of row y0 + i / region_vectors,
  // and at TILE_OFFSET(i) in the local images.
#define TILE_COLUMN(i) (x0 + VECTOR_WIDTH * ((i) % region_vectors))
#define TILE_ROW(i) (y0 + (i) / region_vectors)
#define TILE_OFFSET(i) (((i) / region_vectors) * local_pitch + VECTOR_WIDTH * ((i) % region_vectors + 1))
#define LOCAL_LOAD(p) JOIN(vload, VECTOR_WIDTH)(0, p)
#define LOCAL_STORE(v, p) JOIN(vstore, VECTOR_WIDTH)(v, 0, p)
  const floatv zero = 0.0f;
  for (int i = item; i < region; i += items) {
    const int x = TILE_COLUMN(i), y = TILE_ROW(i);
    const bool inside = x >= 0 && x < g.x && y >= 0 && y < g.y;
    LOCAL_STORE(inside ? load(src + pixel_offset(g, x, y)) : zero, a + TILE_OFFSET(i));
    LOCAL_STORE(inside ? load(c + pixel_offset(g, x, y)) : zero, c_local + TILE_OFFSET(i));
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  __local float* from = a;
  __local float* to = b;
  for (int j = 0; j < steps; ++j) {
    const float half_tau = half_taus[first + j];
    for (int i = item; i < region; i += items) {
      const int x = TILE_COLUMN(i), y = TILE_ROW(i);
      const int row_in_region = i / region_vectors;
      if (row_in_region == 0 || row_in_region == region_rows - 1 || x < 0 || x >= g.x || y < 0 || y >= g.y) {
        continue;
      }
      const int o = TILE_OFFSET(i);
      const floatv v = fed_step_value(LOCAL_LOAD(from + o), LOCAL_LOAD(c_local + o), LOCAL_LOAD(from + o + 1),
                                      LOCAL_LOAD(c_local + o + 1), LOCAL_LOAD(from + o - 1),
                                      LOCAL_LOAD(c_local + o - 1), LOCAL_LOAD(from + o + local_pitch),
                                      LOCAL_LOAD(c_local + o + local_pitch), LOCAL_LOAD(from + o - local_pitch),
                                      LOCAL_LOAD(c_local + o - local_pitch), y > 0, y + 1 < g.y, x, g.x, half_tau,
                                      true);
      LOCAL_STORE(v, to + o);
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    __local float* stepped = to;
    to = from;
    from = stepped;
  }
  for (int t = item; t < tile_rows * (int)get_local_size(0); t += items) {
    const int i = (steps + t / (int)get_local_size(0)) * region_vectors + halo_vectors + t % (int)get_local_size(0);
    const int x = TILE_COLUMN(i), y = TILE_ROW(i);
    if (x < g.x && y < g.y) store(LOCAL_LOAD(from + TILE_OFFSET(i)), dst + pixel_offset(g, x, y));
  }
#undef TILE_COLUMN
#undef TILE_ROW
#undef TILE_OFFSET
#undef LOCAL_LOAD
#undef LOCAL_STORE
}

// Row y of an image whose band of rows [y_begin, y_end) a work-item writes into `image` and whose rows
// beyond the band it keeps in a ring of three rows, `beyond` (row y % 3).
INLINE __global float* band_or_ring_row(__global float* image, __global float* beyond, layout_t g, int y, int y_begin,
                                        int y_end) {
  return y >= y_begin && y < y_end ? image + pixel_offset(g, 0, y) : beyond + (y % 3) * g.z;
}

// A level's smoothing and all its FED steps in one launch, for devices whose work-groups run as threads
// of a CPU: one work-item per work-group (no barriers, which cost PoCL 5-10x), each computing the rows of
// its band (band_rows) as a row wavefront. From `start` it computes the Gaussian (`weights`, `radius`)
// into `smoothed`, with Reflect101 margins as far as `smoothed_reach`; the conductivities from the smoothed rows
// (the conductivity kernel's) just ahead of the first step; and step j's row y as soon as step j - 1 has
// row y + 1, the last step into `result`. Each intermediate image lives in a ring of rows that stays in
// the core's cache, in `rings` as band_scratch.h lays them out (fed_scratch_rows rows of the level's pitch
// per band): three rows per step, steps + 2 rows of conductivities, three smoothed rows beyond the band
// and the Gaussian's vertical pass. The level's images are read once and written once instead of once
// per pass and step. The rows beyond the band that its later steps need (one fewer per step, a
// triangle) are computed again by the neighbouring band with the same instructions, so the result does
// not depend on the band count.
// Steps and half_taus as in fed_steps_in_one_group.
__kernel void smooth_and_diffuse_in_bands(__global const float* start, __global float* smoothed,
                                          __global float* result, __global float* rings, layout_t g,
                                          __constant float* weights, int radius, int smoothed_reach,
                                          __global const float* contrast, int octave, int diffusivity,
                                          __constant float* half_taus, int first, int steps, int bands) {
  int y_begin, y_end;
  if (!band_rows(g.y, bands, &y_begin, &y_end)) return;
  const int c_rows = fed_conductivity_rows(steps);
  __global float* ring = rings + get_global_id(0) * (size_t)(fed_scratch_rows(steps) * g.z) + g.w;
  __global float* c_ring = ring + fed_conductivity_first_row(steps) * g.z;
  __global float* smoothed_beyond = ring + fed_smoothed_first_row(steps) * g.z;
  __global float* vertical = ring + fed_vertical_row(steps) * g.z;
  const float inverse_k2_of_octave = inverse_k2(contrast, octave);
  // The first step's rows reach steps - 1 beyond the band, its conductivities one more, and the smoothed
  // rows those read one more again.
  const int c_end = min(g.y, y_end + steps);
  int c_next = max(0, y_begin - steps);
  int smoothed_next = max(0, c_next - 1);
  for (int t = y_begin - (steps - 1); t < y_end + steps - 1; ++t) {
    for (; c_next < min(t + 2, c_end); ++c_next) {
      for (; smoothed_next <= min(g.y - 1, c_next + 1); ++smoothed_next) {
        __global float* out = band_or_ring_row(smoothed, smoothed_beyond, g, smoothed_next, y_begin, y_end);
        gaussian_row(start, g, smoothed_next, weights, radius, vertical, out);
        // Beyond the band only the conductivities (reach 1) read the row; the responses read the band's.
        const bool in_band = smoothed_next >= y_begin && smoothed_next < y_end;
        extend_row(out, g.x, BORDER_REFLECT101, in_band ? smoothed_reach : 1);
      }
      __global const float* up =
          band_or_ring_row(smoothed, smoothed_beyond, g, reflect101_index(c_next - 1, g.y), y_begin, y_end);
      __global const float* row = band_or_ring_row(smoothed, smoothed_beyond, g, c_next, y_begin, y_end);
      __global const float* down =
          band_or_ring_row(smoothed, smoothed_beyond, g, reflect101_index(c_next + 1, g.y), y_begin, y_end);
      conductivity_row(up, row, down, g.x, inverse_k2_of_octave, diffusivity, c_ring + (c_next % c_rows) * g.z);
    }
    for (int j = 0; j < steps; ++j) {
      const int y = t - j;
      const int later = steps - 1 - j;  // the rows beyond the band that the later steps need
      if (y < max(0, y_begin - later) || y >= min(g.y, y_end + later)) continue;
      const int up = max(y - 1, 0);
      const int down = min(y + 1, g.y - 1);
      // Step j reads step j - 1's rows (`start` for the first step) and writes a ring row (the result
      // for the last step).
      __global const float* src_up = j == 0 ? start + pixel_offset(g, 0, up) : ring + (3 * (j - 1) + up % 3) * g.z;
      __global const float* src = j == 0 ? start + pixel_offset(g, 0, y) : ring + (3 * (j - 1) + y % 3) * g.z;
      __global const float* src_down =
          j == 0 ? start + pixel_offset(g, 0, down) : ring + (3 * (j - 1) + down % 3) * g.z;
      __global float* out = j == steps - 1 ? result + pixel_offset(g, 0, y) : ring + (3 * j + y % 3) * g.z;
      __global const float* c_up = c_ring + (up % c_rows) * g.z;
      __global const float* c_row = c_ring + (y % c_rows) * g.z;
      __global const float* c_down = c_ring + (down % c_rows) * g.z;
      const float half_tau = half_taus[first + j];
      fed_step_row(src_up, src, src_down, c_up, c_row, c_down, y > 0, y + 1 < g.y, out, g.x, half_tau);
    }
  }
}
