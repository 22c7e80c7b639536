// Band kernels of the cpu backend, written once with Google Highway and dispatched at run time to the
// best instruction set of the CPU (AVX-512, AVX2, SSE4, NEON, ...). Each computes the rows
// [y_begin, y_end) of its output; the backend spreads bands over threads. Keeping the row loop inside
// the SIMD translation unit costs one dispatch per band instead of one per row and pass.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kazeslam/scalespace/options.hpp"
#include "kazeslam/scalespace/stages.hpp"

namespace kazeslam::scalespace::cpu {

// A float image in memory; row(y) is data + (y - origin) * stride, so that a buffer holding only some
// rows of an image can be addressed with the image's row numbers.
struct Plane {
  float* data = nullptr;
  std::ptrdiff_t stride = 0;  // floats
  int width = 0;
  int height = 0;
  int origin = 0;
  float* row(int y) const { return data + static_cast<std::ptrdiff_t>(y - origin) * stride; }
};

// A symmetric 1-D kernel such as a Gaussian: weights[0] at the centre, weights[i] at offsets -i and +i.
struct SymmetricKernel {
  const float* weights = nullptr;
  int radius = 0;
};

// Per-thread work space: each of `padded` holds width + 2*pad floats, and `row_pointers` as many
// pointers as the longest vertical kernel.
struct Scratch {
  float* padded[3] = {nullptr, nullptr, nullptr};
  int pad = 0;
  const float** row_pointers = nullptr;
};

// dst = src correlated with `kernel` down the columns and then along the rows (both of the same size).
// `scratch` needs a pad of at least the radius and row pointers for 2 * radius + 1 rows.
void filter_rows(const Plane& src, const SymmetricKernel& kernel, stages::Border border, int y_begin, int y_end,
                 const Scratch& scratch, const Plane& dst);

// AKAZE's scaled Scharr derivative along one axis: the difference taps (-1, 0, 1) along it and the
// smoothing taps (edge, centre, edge) across it, `radius` pixels apart, Reflect101 at the border.
struct DerivativeKernel {
  int radius = 1;
  float edge = 0.0f;
  float centre = 0.0f;
};

// The Scharr derivatives of the gradient magnitude and the conductivity (unnormalised, as AKAZE's).
inline constexpr DerivativeKernel kScharr{1, 3.0f, 10.0f};

// magnitude = |(Dx src, Dy src)| for the derivative kernel `scharr`; returns the largest value in columns
// 1 .. width-2 of the rows (the interior the contrast factor uses). Uses two padded scratch rows.
float magnitude_rows(const Plane& src, const DerivativeKernel& scharr, int y_begin, int y_end, const Scratch& scratch,
                     const Plane& magnitude);

// Adds columns 1 .. width-2 of the rows to the histogram, bin = int(m * (bins-1) / max_magnitude) as
// stages::magnitude_bin. `histogram` holds kHistogramCopies histograms of `bins` counts one after the
// other, and column x counts into copy x % kHistogramCopies: neighbouring pixels fall into the same bin
// so often that one copy made each increment wait for the previous one. bin_row: width scratch integers.
inline constexpr int kHistogramCopies = 4;
void histogram_rows(const Plane& magnitude, int y_begin, int y_end, float max_magnitude, int bins, long* histogram,
                    std::int32_t* bin_row);

// dst = the 2x2 means of src, which is twice dst's size, for rows [y_begin, y_end) of dst: the area
// resampling between octaves when the sizes halve evenly, with the same roundings.
void halve_rows(const Plane& src, int y_begin, int y_end, const Plane& dst);

// det = (Dx(Lx) Dy(Ly) - Dy(Lx)^2) * scale with Lx = Dx(smoothed), Ly = Dy(smoothed), for rows
// [y_begin, y_end), each second derivative as one separable kernel of radius 2 * radius on the image
// mirrored (Reflect101) once. Uses the three padded scratch rows, which need a pad of 2 * radius.
void hessian_rows(const Plane& smoothed, const DerivativeKernel& kernel, float scale, int y_begin, int y_end,
                  const Scratch& scratch, const Plane& det);

// The FED reads each row one pixel beyond both ends. Its buffers start every row on a 64-byte boundary
// (a vector load that straddles two cache lines costs two): row y at origin + y * stride, with origin
// kRowLead floats into 64-byte-aligned storage, which leaves pads on both sides.
inline constexpr int kRowLead = 16;
inline std::ptrdiff_t aligned_row_stride(int width) { return (width + kRowLead + 1 + 15) / 16 * 16; }
// A 64-byte-aligned pointer into `storage`, grown (zero-filled) to hold `floats` from there on.
inline float* aligned_floats(std::vector<float>& storage, std::size_t floats) {
  if (storage.size() < floats + 16) storage.resize(floats + 16, 0.0f);
  const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
  return storage.data() + ((64 - address % 64) % 64) / sizeof(float);
}

// Where fed_band takes its conductances from: c = g(|(Dx smoothed, Dy smoothed)|^2 / k^2) for the
// derivative kernel `scharr`, and between neighbours (c_i + c_j) / 2, zero across the border.
struct Conductivities {
  Plane smoothed;
  DerivativeKernel scharr;
  float k = 1.0f;
  Diffusivity diffusivity = Diffusivity::PeronaMalikG2;
};

// Work space of fed_band for `steps` steps on rows `width` wide, with stride = aligned_row_stride(width)
// and every pointer 64-byte aligned: `ring` 3 * (steps - 1) * stride floats (finite values),
// `conductances` 2 * (steps + 2) * stride floats, `conductivities` 2 * stride floats, `zero_row` width
// zeros, `cursors` 2 * steps ints, and `derivatives` a Scratch with two padded rows.
struct FedScratch {
  float* ring = nullptr;
  float* conductances = nullptr;
  float* conductivities = nullptr;
  const float* zero_row = nullptr;
  int* cursors = nullptr;
  Scratch derivatives;
};

// All FED steps of one level on the rows [y_begin, y_end) of the level, from `start` into `result`, each
// step in conductance form:
// L += tau * (a(x) (L(x+1) - L) - a(x-1) (L - L(x-1)) + b(y) (L(y+1) - L) - b(y-1) (L - L(y-1))).
// Temporally blocked as a wavefront over the rows: step j computes row y as soon as step j-1 has row
// y+1, so each intermediate image lives in a ring of three rows, the conductances are computed as the
// first step reaches their rows and live in a ring too, and the band's rows are read once and written
// once, everything in between staying in L1. The rows beyond the band's that its later steps need (one
// row fewer per step, a triangle) are computed again by the neighbouring band with the same
// instructions, so the result does not depend on the banding. `start` and `result` must be readable one
// pixel left and right of each row (finite values); the zero conductances at the border mean no pixel
// needs a special case.
void fed_band(const Plane& start, const Conductivities& conductivities, const float* taus, int steps, int y_begin,
              int y_end, const FedScratch& scratch, const Plane& result);

// Writes to `out` the x in [begin, end) whose value is above the threshold and strictly above its 8
// neighbours in the rows up, row and down (readable at begin-1 .. end); returns how many.
std::size_t local_maxima_row(const float* up, const float* row, const float* down, std::size_t begin,
                             std::size_t end, float threshold, std::uint32_t* out);

// The instruction set the dispatcher chose, for reports ("AVX3", "AVX2", "NEON", ...).
const char* simd_target();

}  // namespace kazeslam::scalespace::cpu
