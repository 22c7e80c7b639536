// The covariance update's dominant product, P -= W W^T (O(n^2 k) for the n x n covariance and the k
// whitened measurement columns), as a SIMD kernel dispatched at run time to the CPU's widest instruction
// set. Eigen's own product runs at the width the whole project is compiled for (SSE2 by default, whose
// fixed-size types every consumer shares), and its kernel cannot be compiled twice in one program. Also
// the copy of a lower triangle onto the upper one that keeps the covariance exactly symmetric.
#pragma once

#include <cstddef>

namespace kazeslam::slam::kernels {

// P -= W W^T for the symmetric n x n column-major `p` (leading dimension ldp) and the n x k column-major
// `w` (leading dimension ldw): computed on the lower triangle and mirrored, so that the result is exactly
// symmetric. Blocks of columns run in parallel in the caller's TBB arena; the result does not depend on
// the thread count.
void subtract_gram(double* p, std::size_t n, std::size_t ldp, const double* w, std::size_t k, std::size_t ldw);

// Copies columns [first, last) of the lower triangle of the n x n column-major `p` onto rows [first,
// last) of the upper one, dispatched as subtract_gram. A few dozen columns at a time keep the lines of
// the columns being read in cache.
void mirror_lower_columns(double* p, std::size_t n, std::size_t ldp, std::size_t first, std::size_t last);

}  // namespace kazeslam::slam::kernels
