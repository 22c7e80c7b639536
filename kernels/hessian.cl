// The scale-normalised Hessian determinant (stages::hessian_response) with AKAZE's derivative kernels
// of radius s, Reflect101 border: smoothing taps (edge, centre, edge) at (-s, 0, +s) and difference taps
// (-1, +1) at (-s, +s), the weights of stages::derivative_smoothing_kernel.
//
// Each second derivative is separable, as in the cpu backend (HessianRows in cpu_kernels.cpp): Lxx =
// (difference twice across) x (smoothing twice down), Lyy its transpose, Lxy = (smoothing then
// difference) along both. So a vertical pass takes the taps down the five rows y - 2s .. y + 2s of the
// smoothed image into three rows (hessian_vertical_at), and a horizontal pass takes the taps across them
// and forms the determinant (determinant_at): 5 loads and 3 stores, then 13 loads and 1 store per vector,
// where the first derivatives' two passes took 12 + 18 loads and 2 + 1 stores. AKAZE mirrors the first
// derivatives at the border again; composed on the smoothed image mirrored once, that is the same
// wherever the first pass's kernel is symmetric, and the first derivative's negation where it is the
// difference and the mirror's slope is -1 (mirror_slope): Lyy's vertical taps on the rows, Lxx's and
// Lxy's horizontal taps on the columns, within s of the border. A pixel whose slopes are both +1 takes
// the shorter sums: the choice is made per pixel, so that the bits do not depend on the vector width.

// +1 or -1: the slope of the Reflect101 map at coordinate u of a line of n pixels.
INLINE float mirror_slope(int u, int n) {
  if (n == 1) return 1.0f;
  const int period = 2 * n - 2;
  const int folded = (u % period + period) % period;
  return folded < n ? 1.0f : -1.0f;
}

// The same for the lanes column + offset, column + LANES < n, offset in [-reach, reach]. Where no lane
// folds more than once (reach <= n - 2) without the integer division, which no vector unit has.
INLINE floatv mirror_slopes(intv column, int offset, int reach, int n) {
  const intv u = column + offset;
  if (reach <= n - 2) return select((floatv)-1.0f, (floatv)1.0f, u >= 0 && u < n);
  if (n == 1) return (floatv)1.0f;
  const int period = 2 * n - 2;
  const intv folded = (u % period + period) % period;
  return select((floatv)-1.0f, (floatv)1.0f, folded < n);
}

// The derivative kernel's taps and those of its compositions.
typedef struct {
  float edge, centre;                          // the smoothing, at s and 0
  float twice_far, twice_near, twice_centre;  // the smoothing applied twice, at 2s, s and 0
} hessian_taps;

INLINE hessian_taps hessian_taps_of(float edge, float centre) {
  hessian_taps t;
  t.edge = edge;
  t.centre = centre;
  t.twice_far = edge * edge;
  t.twice_near = 2.0f * edge * centre;
  t.twice_centre = centre * centre + 2.0f * edge * edge;
  return t;
}

INLINE floatv smooth_twice(floatv centre, floatv near_pair, floatv far_pair, hessian_taps t) {
  return t.twice_far * far_pair + (t.twice_near * near_pair + t.twice_centre * centre);
}

// The difference applied twice, from the values 2s after and before the centre; mirrored: with the
// mirror's slopes at the first differences' positions (s after and before).
INLINE floatv difference_twice(floatv after, floatv centre, floatv before) { return -2.0f * centre + (after + before); }

INLINE floatv difference_twice_mirrored(floatv after, floatv centre, floatv before, floatv slope_after,
                                        floatv slope_before) {
  return slope_after * (after - centre) - slope_before * (centre - before);
}

// Smoothing, then the difference (taps -edge, -centre, 0, centre, edge at -2s .. 2s); mirrored: with the
// same slopes.
INLINE floatv smooth_then_difference(floatv far_after, floatv near_after, floatv near_before, floatv far_before,
                                     hessian_taps t) {
  return t.edge * (far_after - far_before) + t.centre * (near_after - near_before);
}

INLINE floatv smooth_then_difference_mirrored(floatv far_after, floatv near_after, floatv centre, floatv near_before,
                                              floatv far_before, floatv slope_after, floatv slope_before,
                                              hessian_taps t) {
  return ((slope_after * t.edge) * (far_after - centre) + (slope_before * t.edge) * (centre - far_before)) +
         t.centre * (near_after - near_before);
}

// The vertical taps of Lxx, Lyy and Lxy at row y, the vector at pixel x of the rows 2s and s above and
// below it (reflected) and its own, into xx, yy and xy. `mirrored`: the slopes at rows y + s and y - s
// are not both +1.
INLINE void hessian_vertical_at(__global const float* far_up, __global const float* near_up,
                                __global const float* row, __global const float* near_down,
                                __global const float* far_down, int x, bool mirrored, float slope_down,
                                float slope_up, hessian_taps t, __global float* xx, __global float* yy,
                                __global float* xy) {
  const floatv c = load(row + x), fu = load(far_up + x), nu = load(near_up + x);
  const floatv nd = load(near_down + x), fd = load(far_down + x);
  store(smooth_twice(c, nu + nd, fu + fd, t), xx + x);
  store(mirrored ? difference_twice_mirrored(fd, c, fu, (floatv)slope_down, (floatv)slope_up)
                 : difference_twice(fd, c, fu),
        yy + x);
  // Lxy's vertical taps smooth first: symmetric, so no slopes.
  store(smooth_then_difference(fd, nd, nu, fu, t), xy + x);
}

// The source rows and slopes of row y's vertical taps.
typedef struct {
  __global const float *far_up, *near_up, *row, *near_down, *far_down;
  float slope_down, slope_up;
  bool mirrored;
} hessian_source_rows;

INLINE hessian_source_rows hessian_source_rows_of(__global const float* smoothed, layout_t g, int y, int s) {
  hessian_source_rows r;
  r.far_up = smoothed + pixel_offset(g, 0, reflect101_index(y - 2 * s, g.y));
  r.near_up = smoothed + pixel_offset(g, 0, reflect101_index(y - s, g.y));
  r.row = smoothed + pixel_offset(g, 0, y);
  r.near_down = smoothed + pixel_offset(g, 0, reflect101_index(y + s, g.y));
  r.far_down = smoothed + pixel_offset(g, 0, reflect101_index(y + 2 * s, g.y));
  r.slope_down = mirror_slope(y + s, g.y);
  r.slope_up = mirror_slope(y - s, g.y);
  r.mirrored = r.slope_down < 0.0f || r.slope_up < 0.0f;
  return r;
}

INLINE void hessian_vertical_of(hessian_source_rows r, int x, hessian_taps t, __global float* xx, __global float* yy,
                                __global float* xy) {
  hessian_vertical_at(r.far_up, r.near_up, r.row, r.near_down, r.far_down, x, r.mirrored, r.slope_down, r.slope_up,
                      t, xx, yy, xy);
}

// det = (Lxx Lyy - Lxy^2) scale, scale = s^4, at the vector x of the vertical passes' rows (pixel 0 of
// each; their margins hold the reflected borders as far as 2s). The lanes within s of a border whose
// slopes are not both +1 take the mirrored sums.
INLINE floatv determinant_at(__global const float* xx, __global const float* yy, __global const float* xy, int x,
                             int width, int s, hessian_taps t, float scale) {
  const floatv xx_after = load_unaligned(xx + x + 2 * s), xx_centre = load(xx + x);
  const floatv xx_before = load_unaligned(xx + x - 2 * s);
  const floatv xy_far_after = load_unaligned(xy + x + 2 * s), xy_near_after = load_unaligned(xy + x + s);
  const floatv xy_near_before = load_unaligned(xy + x - s), xy_far_before = load_unaligned(xy + x - 2 * s);
  floatv lxx = difference_twice(xx_after, xx_centre, xx_before);
  floatv lxy = smooth_then_difference(xy_far_after, xy_near_after, xy_near_before, xy_far_before, t);
  if (x < s || x + VECTOR_WIDTH + s > width) {
    const intv column = x + LANES;
    const floatv slope_after = mirror_slopes(column, s, s, width);
    const floatv slope_before = mirror_slopes(column, -s, s, width);
    const intv inside = slope_after > 0.0f && slope_before > 0.0f;
    lxx = select(difference_twice_mirrored(xx_after, xx_centre, xx_before, slope_after, slope_before), lxx, inside);
    lxy = select(smooth_then_difference_mirrored(xy_far_after, xy_near_after, load(xy + x), xy_near_before,
                                                 xy_far_before, slope_after, slope_before, t),
                 lxy, inside);
  }
  const floatv lyy = smooth_twice(load(yy + x), load_unaligned(yy + x - s) + load_unaligned(yy + x + s),
                                  load_unaligned(yy + x - 2 * s) + load_unaligned(yy + x + 2 * s), t);
  return (lxx * lyy - lxy * lxy) * scale;
}

// The vertical passes of a level into three images one above the other in `vertical` (Lxx's rows [0,
// height), Lyy's [height, 2 height), Lxy's [2 height, 3 height)), so that one extend_rows fills the
// margins of all three.
__kernel void hessian_vertical(__global const float* smoothed, __global float* vertical, layout_t g, int s,
                               float edge, float centre) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  const int row = pixel_offset(g, 0, y);
  const int image = g.y * g.z;
  hessian_vertical_of(hessian_source_rows_of(smoothed, g, y, s), x, hessian_taps_of(edge, centre), vertical + row,
                      vertical + image + row, vertical + 2 * image + row);
}

// The response from the vertical passes of hessian_vertical, their margins filled.
__kernel void hessian_determinant(__global const float* vertical, __global float* response, layout_t g, int s,
                                  float edge, float centre, float scale) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  const int row = pixel_offset(g, 0, y);
  const int image = g.y * g.z;
  store(determinant_at(vertical + row, vertical + image + row, vertical + 2 * image + row, x, g.x, s,
                       hessian_taps_of(edge, centre), scale),
        response + row + x);
}

// The whole response of a level and its candidates in one launch for devices whose work-groups run as
// threads of a CPU, a work-item per band of rows (band_rows). Each response row takes its vertical passes
// into three rows of the work-item's own, their margins filled by it, and then its horizontal pass: the
// rows stay in the core's cache. The band's response rows go to `response`; the row above the band and
// the row below it, which the candidate test of the band's first and last rows reads, are computed too,
// into rows of their own, with the same instructions as the neighbouring band's. Candidates as
// find_candidates, with the same arguments. `rows` holds them as band_scratch.h lays them out
// (hessian_scratch_rows rows of the level's pitch per band).
__kernel void hessian_in_bands(__global const float* smoothed, __global float* response, __global float* rows,
                               layout_t g, int s, float edge, float centre, float scale, int bands, int border,
                               float threshold, __global uint* counters, int level, __global int* candidates,
                               int first_candidate, uint capacity) {
  int y_begin, y_end;
  if (!band_rows(g.y, bands, &y_begin, &y_end)) return;
  const hessian_taps t = hessian_taps_of(edge, centre);
  __global float* xx = rows + get_global_id(0) * (size_t)(hessian_scratch_rows() * g.z) + g.w;
  __global float* yy = xx + g.z;
  __global float* xy = yy + g.z;
  __global float* above = xx + hessian_above_row() * g.z;  // response row y_begin - 1
  __global float* below = above + g.z;                      // response row y_end
  const int first = max(0, y_begin - 1);
  const int last = min(g.y - 1, y_end);
  for (int y = first; y <= last; ++y) {
    const hessian_source_rows source = hessian_source_rows_of(smoothed, g, y, s);
    for (int x = 0; x < g.x; x += VECTOR_WIDTH) hessian_vertical_of(source, x, t, xx, yy, xy);
    extend_row(xx, g.x, BORDER_REFLECT101, 2 * s);
    extend_row(yy, g.x, BORDER_REFLECT101, 2 * s);
    extend_row(xy, g.x, BORDER_REFLECT101, 2 * s);
    __global float* out = y < y_begin ? above : y >= y_end ? below : response + pixel_offset(g, 0, y);
    for (int x = 0; x < g.x; x += VECTOR_WIDTH) store(determinant_at(xx, yy, xy, x, g.x, s, t, scale), out + x);
    // Row y - 1 of the band now has its rows above and below.
    const int tested = y - 1;
    if (tested < y_begin || tested >= y_end || tested < border || tested >= g.y - border) continue;
    __global const float* tested_up = tested - 1 < y_begin ? above : response + pixel_offset(g, 0, tested - 1);
    __global const float* tested_row = response + pixel_offset(g, 0, tested);
    __global const float* tested_down = y >= y_end ? below : out;
    for (int x = border; x < g.x - border; x += VECTOR_WIDTH) {
      candidates_at(tested_up + x, tested_row + x, tested_down + x, x, tested, g.x, border, threshold,
                    counters + level, candidates + 5 * (size_t)first_candidate, capacity);
    }
  }
}
