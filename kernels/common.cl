// Definitions shared by the scale-space kernels (OpenCL C 1.2). The host side is
// src/scalespace/opencl_backend.cpp; every kernel computes one equation of
// include/kazeslam/scalespace/stages.hpp, which is the ground truth.

// Kernels over image rows compute VECTOR_WIDTH consecutive pixels per work-item (a build option: 4, 8
// or 16), with vector loads and stores. PoCL 3.1 does not vectorise these kernels across work-items:
// one pixel per work-item, a 5-tap vertical Gaussian of 640x480 took 1.8 ms, 0.2 ms with float8 and
// 0.15 ms with float16. On GPUs a float4 per work-item keeps the loads coalesced.

// Helpers are always inlined: PoCL leaves some calls out of line otherwise.
#define INLINE inline __attribute__((always_inline))

#define JOIN_(a, b) a##b
#define JOIN(a, b) JOIN_(a, b)
typedef JOIN(float, VECTOR_WIDTH) floatv;
typedef JOIN(int, VECTOR_WIDTH) intv;
typedef JOIN(uint, VECTOR_WIDTH) uintv;
#define load(p) JOIN(vload, VECTOR_WIDTH)(0, p)
// The same load as the dereference of a vector type aligned to 4 bytes, which LLVM makes one unaligned
// vector load. PoCL 3.1 compiled the Hessian's vload at offsets of +-s (a kernel argument) into pairs of
// 8-byte loads: with this one `hessian_in_bands` takes 12% less time against `smooth_and_diffuse_in_bands`
// in the same `perf record` runs. Elsewhere vload measured as fast or faster (the Gaussians 30% slower
// with this one).
typedef floatv __attribute__((aligned(4))) floatv_unaligned;
#define load_unaligned(p) (*(__global const floatv_unaligned*)(p))
// Stores of a work-item's vector to pixel x of a row, x a multiple of VECTOR_WIDTH: aligned (see
// layout_t), so a plain vector store. PoCL 3.1 splits a vstore16 into three stores of 16, 16 and 32
// bytes; the vector assignment is one.
#define store(value, p) (*(__global floatv*)(p) = (value))
// Stores at other columns (the right margin of a row whose width is not a multiple of VECTOR_WIDTH).
#define store_unaligned(value, p) JOIN(vstore, VECTOR_WIDTH)(value, 0, p)
#define as_uintv JOIN(as_uint, VECTOR_WIDTH)
#if VECTOR_WIDTH == 4
#define LANES ((intv)(0, 1, 2, 3))
#elif VECTOR_WIDTH == 8
#define LANES ((intv)(0, 1, 2, 3, 4, 5, 6, 7))
#elif VECTOR_WIDTH == 16
#define LANES ((intv)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#else
#error "VECTOR_WIDTH must be 4, 8 or 16"
#endif

INLINE uint horizontal_max(uintv v) {
#if VECTOR_WIDTH == 16
  const uint8 m8 = max(v.lo, v.hi);
  const uint4 m4 = max(m8.lo, m8.hi);
#elif VECTOR_WIDTH == 8
  const uint4 m4 = max(v.lo, v.hi);
#else
  const uint4 m4 = v;
#endif
  const uint2 m2 = max(m4.lo, m4.hi);
  return max(m2.x, m2.y);
}

// The layout of a device image: x = width, y = height, z = row pitch in floats (a multiple of 16), w =
// the offset of pixel (0, 0) and the width of the margins before and after each row (a multiple of
// VECTOR_WIDTH, at least the reach of any kernel's horizontal taps), followed by one more vector after
// the row. Buffers start aligned, so a vector at a multiple of VECTOR_WIDTH columns is aligned. Kernels
// with horizontal taps read the margins, which extend_rows fills by the image's border rule beforehand:
// every tap is then one plain vector load, so that neighbouring lanes and work-items read neighbouring
// addresses. The lanes of a row's last vector beyond the width compute values no pixel reads.
typedef int4 layout_t;

INLINE int pixel_offset(layout_t g, int x, int y) { return g.w + y * g.z + x; }

// Border rules of stages::border_index.
#define BORDER_REPLICATE 0
#define BORDER_REFLECT101 1

INLINE int replicate_index(int i, int n) { return clamp(i, 0, n - 1); }

INLINE int reflect101_index(int i, int n) {
  if (i >= 0 && i < n) return i;
  if (n == 1) return 0;
  const int period = 2 * n - 2;
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - i;
}

INLINE int border_index(int i, int n, int border) {
  return border == BORDER_REPLICATE ? replicate_index(i, n) : reflect101_index(i, n);
}

// Pixels first .. first + VECTOR_WIDTH - 1 of a row of `width` pixels, those outside the row replaced by
// the pixels the border rule maps them to; `reach` bounds how far outside the lanes that matter lie.
// One reflection (or the clamp of replicate) maps every such lane into the row's first or last vector,
// so that one load and a permutation make the vector; lanes gathered one by one remain for reaches
// beyond a vector or the row (large kernels, tiny levels).
INLINE floatv load_row(__global const float* row, int first, int width, int border, int reach) {
  if (first >= 0 && first + VECTOR_WIDTH <= width) return load(row + first);
  if (border == BORDER_REPLICATE || (reach < VECTOR_WIDTH && reach < width)) {
    const int base = first < 0 ? 0 : width - VECTOR_WIDTH;
    intv i = first + LANES;
    if (border == BORDER_REPLICATE) {
      i = clamp(i, 0, width - 1);
    } else {
      i = select(i, -i, i < 0);
      i = select(i, 2 * width - 2 - i, i >= width);
    }
    return shuffle(load(row + base), as_uintv(clamp(i - base, 0, VECTOR_WIDTH - 1)));
  }
  float lanes[VECTOR_WIDTH];
  for (int lane = 0; lane < VECTOR_WIDTH; ++lane) lanes[lane] = row[border_index(first + lane, width, border)];
  return load(lanes);
}

// Fills the first `reach` columns of the margins on both sides of a row `width` pixels wide with the
// pixels the border rule maps them to.
INLINE void extend_row(__global float* row, int width, int border, int reach) {
  for (int p = 0; p < reach; p += VECTOR_WIDTH) {
    store(load_row(row, -p - VECTOR_WIDTH, width, border, reach), row - p - VECTOR_WIDTH);
    store_unaligned(load_row(row, width + p, width, border, reach), row + width + p);
  }
}

// An 8-bit frame as the floats in [0, 1] the other kernels read: each byte times `scale`, the float
// nearest 1 / 255, which is what the host's cv::Mat::convertTo(CV_32F, 1 / 255.0) multiplies by, so
// that the levels are the same bit for bit whichever side converts. `bytes` has the layout of `image`
// in bytes; a quarter of the float image's bytes cross to the device.
__kernel void unit_from_bytes(__global const uchar* bytes, __global float* image, layout_t g, float scale) {
  const int x = get_global_id(0) * VECTOR_WIDTH;
  const int y = get_global_id(1);
  if (x >= g.x || y >= g.y) return;
  const int at = pixel_offset(g, x, y);
  store(JOIN(convert_float, VECTOR_WIDTH)(JOIN(vload, VECTOR_WIDTH)(0, bytes + at)) * scale, image + at);
}

// extend_row on each row of an image (work-item y: row y).
__kernel void extend_rows(__global float* image, layout_t g, int border, int reach) {
  const int y = get_global_id(0);
  if (y >= g.y) return;
  extend_row(image + pixel_offset(g, 0, y), g.x, border, reach);
}

// The rows [height b / bands, height (b + 1) / bands) of band b = get_global_id(0), for the kernels that
// run a work-item per band of rows on devices whose work-groups are threads of a CPU; false for the
// work-items beyond the bands.
INLINE bool band_rows(int height, int bands, int* y_begin, int* y_end) {
  const int band = get_global_id(0);
  if (band >= bands) return false;
  *y_begin = height * band / bands;
  *y_end = height * (band + 1) / bands;
  return true;
}

// The unnormalised 3x3 Scharr derivatives (weights 3, 10, 3) of the lanes at `row`, with the same
// columns of the rows above and below at `up` and `down`, summed in the order of stages::scharr.
INLINE void scharr_in_rows(__global const float* up, __global const float* row, __global const float* down, floatv* dx,
                           floatv* dy) {
  const floatv up_left = load(up - 1), up_centre = load(up), up_right = load(up + 1);
  const floatv down_left = load(down - 1), down_centre = load(down), down_right = load(down + 1);
  *dx = 3.0f * (up_right - up_left) + 10.0f * (load(row + 1) - load(row - 1)) + 3.0f * (down_right - down_left);
  *dy = (3.0f * down_left + 10.0f * down_centre + 3.0f * down_right) -
        (3.0f * up_left + 10.0f * up_centre + 3.0f * up_right);
}

// scharr_in_rows at the lanes at (x, y) of an image, Reflect101 border (rows here, columns by the
// margins).
INLINE void scharr_at(__global const float* image, layout_t g, int x, int y, floatv* dx, floatv* dy) {
  scharr_in_rows(image + pixel_offset(g, x, reflect101_index(y - 1, g.y)), image + pixel_offset(g, x, y),
                 image + pixel_offset(g, x, reflect101_index(y + 1, g.y)), dx, dy);
}
