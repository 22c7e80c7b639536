// The nonlinear diffusion: conductivity of each level and the explicit FED steps.

// Values of the `diffusivity` argument (the host maps kazeslam::scalespace::Diffusivity to them).
#define DIFFUSIVITY_G1 0
#define DIFFUSIVITY_G2 1
#define DIFFUSIVITY_WEICKERT 2
#define DIFFUSIVITY_CHARBONNIER 3

// stages::conductivity.
INLINE floatv conductivity_of(floatv gradient_squared, float k, int diffusivity) {
  const floatv ratio = gradient_squared / (k * k);
  switch (diffusivity) {
    case DIFFUSIVITY_G1: return exp(-ratio);
    case DIFFUSIVITY_WEICKERT: return 1.0f - exp(-3.315f / (ratio * ratio * ratio * ratio));
    case DIFFUSIVITY_CHARBONNIER: return 1.0f / sqrt(1.0f + ratio);
    default: return 1.0f / (1.0f + ratio);
  }
}

// c = g(|Scharr(smoothed)|^2 / k^2), with k the contrast factor of the image times 0.75 per octave,
// multiplied once per octave as the reference does. The margins of `smoothed` hold its reflected border.
__kernel void conductivity(__global const float* smoothed, __global float* c, layout_t g,
                           __global const float* contrast, int octave, int diffusivity) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  float k = *contrast;
  for (int o = 0; o < octave; ++o) k *= 0.75f;
  floatv dx, dy;
  scharr_at(smoothed, g, x, y, &dx, &dy);
  store(conductivity_of(dx * dx + dy * dy, k, diffusivity), c + pixel_offset(g, x, y));
}

// One explicit step (stages::fed_step) of the vector at (x, y): L += tau/2 * sum over the 4 neighbours
// j inside the image of (c_i + c_j)(L_j - L_i), no flux across the border, summed in the reference's
// order. The neighbours beyond the left and right borders are read from the row margins and discarded.
INLINE void fed_step_at(__global const float* src, __global float* dst, __global const float* c, layout_t g, int x,
                        int y, float half_tau) {
  __global const float* row = src + pixel_offset(g, x, y);
  __global const float* c_row = c + pixel_offset(g, x, y);
  const floatv v = load(row);
  const floatv ci = load(c_row);
  const intv column = x + LANES;
  const floatv zero = 0.0f;
  floatv flux = select(zero, (ci + load(c_row + 1)) * (load(row + 1) - v), column + 1 < g.x);
  flux += select(zero, (ci + load(c_row - 1)) * (load(row - 1) - v), column > 0);
  if (y + 1 < g.y) flux += (ci + load(c_row + g.z)) * (load(row + g.z) - v);
  if (y > 0) flux += (ci + load(c_row - g.z)) * (load(row - g.z) - v);
  store(v + half_tau * flux, dst + pixel_offset(g, x, y));
}

// One step over the image, one vector per work-item.
__kernel void fed_step(__global const float* src, __global float* dst, __global const float* c, layout_t g,
                       float half_tau) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  fed_step_at(src, dst, c, g, x, y, half_tau);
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
