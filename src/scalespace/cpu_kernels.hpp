// Row kernels of the cpu backend, written once with Google Highway and dispatched at run time to the
// best instruction set of the CPU (AVX-512, AVX2, SSE4, NEON, ...). Each works on one image row of
// `n` pixels; "padded" inputs must be readable `pad` pixels before 0 and after n-1, where the caller has
// extended the row by its border rule.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kazeslam/scalespace/options.hpp"

namespace kazeslam::scalespace::cpu {

// out[x] = sum_i weights[i] * rows[i][x]
void weighted_sum_rows(const float* const* rows, const float* weights, int count, float* out, std::size_t n);

// out[x] = sum_i weights[i] * padded[x + offsets[i]]
void tap_row(const float* padded, const int* offsets, const float* weights, int count, float* out, std::size_t n);

// out[x] = g(gx^2 + gy^2) for the diffusivity, with contrast factor k.
void conductivity_row(const float* gx, const float* gy, float k, Diffusivity diffusivity, float* out, std::size_t n);

// out[x] = |(gx, gy)|
void magnitude_row(const float* gx, const float* gy, float* out, std::size_t n);

// One FED step of row y: L_up, L_down, c_up, c_down are rows y-1 and y+1 (the row itself at the border,
// which makes their flux zero); at the row's ends the missing neighbour has no flux either.
void fed_row(const float* L_up, const float* L_centre, const float* L_down, const float* c_up,
             const float* c_centre, const float* c_down, float half_tau, float* out, std::size_t n);

// out[x] = (lxx lyy - lxy^2) * scale
void determinant_row(const float* lxx, const float* lyy, const float* lxy, float scale, float* out, std::size_t n);

// Writes to `out` the x in [begin, end) whose value is above the threshold and strictly above its 8
// neighbours in the rows up, row and down (readable at begin-1 .. end); returns how many.
std::size_t local_maxima_row(const float* up, const float* row, const float* down, std::size_t begin,
                             std::size_t end, float threshold, std::uint32_t* out);

// The instruction set the dispatcher chose, for reports ("AVX3", "AVX2", "NEON", ...).
const char* simd_target();

}  // namespace kazeslam::scalespace::cpu
