// The scale-normalised Hessian determinant (stages::hessian_response) with AKAZE's derivative kernels
// of radius s, Reflect101 border: smoothing taps (edge, centre, edge) at (-s, 0, +s) and difference taps
// (-1, +1) at (-s, +s), the weights of stages::derivative_smoothing_kernel. Each kernel below applies a
// 2-D separable kernel directly, horizontal taps first and in the reference's order; the zero taps of
// the reference add exact zeros. The margins of the inputs hold their reflected borders; `up`, `row` and
// `down` point to the work-item's pixels of the rows y - s, y, y + s.

// Horizontal difference, then vertical smoothing: Dx. Horizontal smoothing, then vertical difference: Dy.
INLINE floatv dx_at(__global const float* up, __global const float* row, __global const float* down, int s, float edge,
                    float centre) {
  return edge * (load(up + s) - load(up - s)) + centre * (load(row + s) - load(row - s)) +
         edge * (load(down + s) - load(down - s));
}

INLINE floatv smoothing_at(__global const float* row, int s, float edge, float centre) {
  return edge * load(row - s) + centre * load(row) + edge * load(row + s);
}

INLINE floatv dy_at(__global const float* up, __global const float* down, int s, float edge, float centre) {
  return smoothing_at(down, s, edge, centre) - smoothing_at(up, s, edge, centre);
}

// Lx = Dx(L) into rows [0, height) of `derivatives`, Ly = Dy(L) into rows [height, 2 height), so that
// one extend_rows fills the margins of both.
__kernel void hessian_first_derivatives(__global const float* smoothed, __global float* derivatives, layout_t g,
                                        int s, float edge, float centre) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  __global float* lx = derivatives;
  __global float* ly = derivatives + g.y * g.z;
  __global const float* up = smoothed + pixel_offset(g, x, reflect101_index(y - s, g.y));
  __global const float* row = smoothed + pixel_offset(g, x, y);
  __global const float* down = smoothed + pixel_offset(g, x, reflect101_index(y + s, g.y));
  const int i = pixel_offset(g, x, y);
  store(dx_at(up, row, down, s, edge, centre), lx + i);
  store(dy_at(up, down, s, edge, centre), ly + i);
}

// det = (Lxx Lyy - Lxy^2) scale with Lxx = Dx(Lx), Lxy = Dy(Lx), Lyy = Dy(Ly), scale = s^4.
__kernel void hessian_determinant(__global const float* derivatives, __global float* response, layout_t g, int s,
                                  float edge, float centre, float scale) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  __global const float* lx = derivatives;
  __global const float* ly = derivatives + g.y * g.z;
  const int up = pixel_offset(g, x, reflect101_index(y - s, g.y));
  const int i = pixel_offset(g, x, y);
  const int down = pixel_offset(g, x, reflect101_index(y + s, g.y));
  const floatv lxx = dx_at(lx + up, lx + i, lx + down, s, edge, centre);
  const floatv lxy = dy_at(lx + up, lx + down, s, edge, centre);
  const floatv lyy = dy_at(ly + up, ly + down, s, edge, centre);
  store((lxx * lyy - lxy * lxy) * scale, response + i);
}
