// The patch search's inner product: a template correlated with every position of a search region, as a
// SIMD kernel dispatched at run time to the CPU's widest instruction set. Computed directly, vectorised
// across the positions of a row, it beats cv::matchTemplate's transform-based path by an order of
// magnitude at the sizes of the active search (13x13 templates, regions of 10 to 100 positions a side).
#pragma once

#include <cstddef>

namespace kazeslam::slam::kernels {

// out(y, x) = sum over (r, c) of templ(r, c) * region(y + r, x + c) for the `rows` x `cols` positions of
// a `size` x `size` template; `region` has rows + size - 1 rows of at least cols + size - 1 floats
// (`region_stride` apart), `templ` is row-major, `out` has rows rows `out_stride` apart.
void correlate(const float* region, std::size_t region_stride, const float* templ, int size, int rows, int cols,
               float* out, std::size_t out_stride);

// scores[i] /= sqrt(template_energy * window_variance[i]), clamped to [-1, 1]; 0 where that denominator is
// below 1e-6 (a flat window correlates with nothing).
void normalise_scores(float* scores, const float* window_variance, std::size_t count, float template_energy);

}  // namespace kazeslam::slam::kernels
