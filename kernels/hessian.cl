// The scale-normalised Hessian determinant (stages::hessian_response) with AKAZE's derivative kernels
// of radius s, Reflect101 border: smoothing taps (edge, centre, edge) at (-s, 0, +s) and difference taps
// (-1, +1) at (-s, +s), the weights of stages::derivative_smoothing_kernel. Each kernel below applies a
// 2-D separable kernel directly, horizontal taps first and in the reference's order; the zero taps of
// the reference add exact zeros (their loads: load_unaligned, see common.cl). The margins of the inputs
// hold their reflected borders; `up`, `row` and `down` point to the rows y - s, y, y + s (reflected at
// the borders): to the vector's pixels in dx_at, smoothing_at and dy_at, to pixel 0 of the rows
// elsewhere.

// Horizontal difference, then vertical smoothing: Dx. Horizontal smoothing, then vertical difference: Dy.
INLINE floatv dx_at(__global const float* up, __global const float* row, __global const float* down, int s, float edge,
                    float centre) {
  return edge * (load_unaligned(up + s) - load_unaligned(up - s)) +
         centre * (load_unaligned(row + s) - load_unaligned(row - s)) +
         edge * (load_unaligned(down + s) - load_unaligned(down - s));
}

INLINE floatv smoothing_at(__global const float* row, int s, float edge, float centre) {
  return edge * load_unaligned(row - s) + centre * load_unaligned(row) + edge * load_unaligned(row + s);
}

INLINE floatv dy_at(__global const float* up, __global const float* down, int s, float edge, float centre) {
  return smoothing_at(down, s, edge, centre) - smoothing_at(up, s, edge, centre);
}

// Lx = Dx(L) and Ly = Dy(L) at the vector x of the rows up, row and down of L.
INLINE void first_derivatives_at(__global const float* up, __global const float* row, __global const float* down,
                                 int x, int s, float edge, float centre, __global float* lx, __global float* ly) {
  store(dx_at(up + x, row + x, down + x, s, edge, centre), lx + x);
  store(dy_at(up + x, down + x, s, edge, centre), ly + x);
}

// det = (Lxx Lyy - Lxy^2) scale with Lxx = Dx(Lx), Lxy = Dy(Lx), Lyy = Dy(Ly), scale = s^4, at the vector
// x of the rows of Lx and Ly.
INLINE floatv determinant_at(__global const float* lx_up, __global const float* lx_row, __global const float* lx_down,
                             __global const float* ly_up, __global const float* ly_down, int x, int s, float edge,
                             float centre, float scale) {
  const floatv lxx = dx_at(lx_up + x, lx_row + x, lx_down + x, s, edge, centre);
  const floatv lxy = dy_at(lx_up + x, lx_down + x, s, edge, centre);
  const floatv lyy = dy_at(ly_up + x, ly_down + x, s, edge, centre);
  return (lxx * lyy - lxy * lxy) * scale;
}

// Lx into rows [0, height) of `derivatives`, Ly into rows [height, 2 height), so that one extend_rows
// fills the margins of both.
__kernel void hessian_first_derivatives(__global const float* smoothed, __global float* derivatives, layout_t g,
                                        int s, float edge, float centre) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  const int row = pixel_offset(g, 0, y);
  first_derivatives_at(smoothed + pixel_offset(g, 0, reflect101_index(y - s, g.y)), smoothed + row,
                       smoothed + pixel_offset(g, 0, reflect101_index(y + s, g.y)), x, s, edge, centre,
                       derivatives + row, derivatives + g.y * g.z + row);
}

// The response from the derivatives of hessian_first_derivatives, their margins filled.
__kernel void hessian_determinant(__global const float* derivatives, __global float* response, layout_t g, int s,
                                  float edge, float centre, float scale) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  __global const float* lx = derivatives;
  __global const float* ly = derivatives + g.y * g.z;
  const int up = pixel_offset(g, 0, reflect101_index(y - s, g.y));
  const int row = pixel_offset(g, 0, y);
  const int down = pixel_offset(g, 0, reflect101_index(y + s, g.y));
  store(determinant_at(lx + up, lx + row, lx + down, ly + up, ly + down, x, s, edge, centre, scale),
        response + row + x);
}

// The whole response of a level and its candidates in one launch for devices whose work-groups run as
// threads of a CPU, a work-item per band of rows (band_rows). The rows of Lx and Ly live in rings of
// 2 s + 1 rows each, computed just ahead of the response rows that read them, their margins filled by
// the work-item: they stay in the core's cache. Every row a response row reads, reflected or not, lies
// within s rows of it, so the ring holds them all. The band's response rows go to `response`; the row
// above the band and the row below it, which the candidate test of the band's first and last rows reads,
// are computed too, into rows of their own. Candidates as find_candidates, with the same arguments.
// `rings` holds them as band_scratch.h lays them out (hessian_scratch_rows rows of the level's pitch per
// band). A band computes the rows beyond its own with the same instructions as its neighbour.
__kernel void hessian_in_bands(__global const float* smoothed, __global float* response, __global float* rings,
                               layout_t g, int s, float edge, float centre, float scale, int bands, int border,
                               float threshold, __global uint* counters, int level, __global int* candidates,
                               int first_candidate, uint capacity) {
  int y_begin, y_end;
  if (!band_rows(g.y, bands, &y_begin, &y_end)) return;
  const int ring_rows = hessian_derivative_rows(s);
  __global float* lx = rings + get_global_id(0) * (size_t)(hessian_scratch_rows(s) * g.z) + g.w;
  __global float* ly = lx + ring_rows * g.z;
  __global float* above = lx + hessian_above_row(s) * g.z;  // response row y_begin - 1
  __global float* below = above + g.z;           // response row y_end
  const int first = max(0, y_begin - 1);
  const int last = min(g.y - 1, y_end);
  int next = max(0, first - s);  // the next derivative row to compute
  for (int y = first; y <= last; ++y) {
    for (; next <= min(g.y - 1, y + s); ++next) {
      __global const float* row = smoothed + pixel_offset(g, 0, next);
      __global const float* up = smoothed + pixel_offset(g, 0, reflect101_index(next - s, g.y));
      __global const float* down = smoothed + pixel_offset(g, 0, reflect101_index(next + s, g.y));
      __global float* lx_row = lx + (next % ring_rows) * g.z;
      __global float* ly_row = ly + (next % ring_rows) * g.z;
      for (int x = 0; x < g.x; x += VECTOR_WIDTH) {
        first_derivatives_at(up, row, down, x, s, edge, centre, lx_row, ly_row);
      }
      extend_row(lx_row, g.x, BORDER_REFLECT101, s);
      extend_row(ly_row, g.x, BORDER_REFLECT101, s);
    }
    const int up = (reflect101_index(y - s, g.y) % ring_rows) * g.z;
    const int row = (y % ring_rows) * g.z;
    const int down = (reflect101_index(y + s, g.y) % ring_rows) * g.z;
    __global float* out = y < y_begin ? above : y >= y_end ? below : response + pixel_offset(g, 0, y);
    for (int x = 0; x < g.x; x += VECTOR_WIDTH) {
      store(determinant_at(lx + up, lx + row, lx + down, ly + up, ly + down, x, s, edge, centre, scale), out + x);
    }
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
