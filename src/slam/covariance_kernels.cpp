// Highway's foreach_target compiles this file once per instruction set; HWY_DYNAMIC_DISPATCH picks one.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "slam/covariance_kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <algorithm>

#include <hwy/highway.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "slam/covariance_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace kazeslam::slam::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Columns [first, last) of the lower triangle, `first` a multiple of four. Column blocks of four: per
// measurement column r, two vectors of W's rows i.. and four broadcasts of W(j0..j0+3, r) feed eight
// independent multiply-adds, so that the loop is bound by arithmetic rather than by loads. Rows below
// the diagonal block are all computed, so a few entries of the block above the diagonal change too: the
// caller mirrors the columns' lower part over them.
void SubtractGram(double* p, std::size_t n, std::size_t ldp, const double* w, std::size_t k, std::size_t ldw,
                  std::size_t first, std::size_t last) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  constexpr std::size_t kColumns = 4;
  const auto scalar_entry = [&](std::size_t i, std::size_t j) {
    double sum = 0.0;
    for (std::size_t r = 0; r < k; ++r) sum += w[i + r * ldw] * w[j + r * ldw];
    p[i + j * ldp] -= sum;
  };

  std::size_t j0 = first;
  for (; j0 + kColumns <= last; j0 += kColumns) {
    double* column0 = p + j0 * ldp;
    double* column1 = column0 + ldp;
    double* column2 = column1 + ldp;
    double* column3 = column2 + ldp;
    std::size_t i = j0;
    for (; i + 2 * lanes <= n; i += 2 * lanes) {
      auto a0 = hn::Zero(d), a1 = hn::Zero(d), a2 = hn::Zero(d), a3 = hn::Zero(d);
      auto b0 = hn::Zero(d), b1 = hn::Zero(d), b2 = hn::Zero(d), b3 = hn::Zero(d);
      for (std::size_t r = 0; r < k; ++r) {
        const double* wr = w + r * ldw;
        const auto upper = hn::LoadU(d, wr + i);
        const auto lower = hn::LoadU(d, wr + i + lanes);
        const auto w0 = hn::Set(d, wr[j0]), w1 = hn::Set(d, wr[j0 + 1]);
        const auto w2 = hn::Set(d, wr[j0 + 2]), w3 = hn::Set(d, wr[j0 + 3]);
        a0 = hn::MulAdd(upper, w0, a0);
        b0 = hn::MulAdd(lower, w0, b0);
        a1 = hn::MulAdd(upper, w1, a1);
        b1 = hn::MulAdd(lower, w1, b1);
        a2 = hn::MulAdd(upper, w2, a2);
        b2 = hn::MulAdd(lower, w2, b2);
        a3 = hn::MulAdd(upper, w3, a3);
        b3 = hn::MulAdd(lower, w3, b3);
      }
      hn::StoreU(hn::Sub(hn::LoadU(d, column0 + i), a0), d, column0 + i);
      hn::StoreU(hn::Sub(hn::LoadU(d, column0 + i + lanes), b0), d, column0 + i + lanes);
      hn::StoreU(hn::Sub(hn::LoadU(d, column1 + i), a1), d, column1 + i);
      hn::StoreU(hn::Sub(hn::LoadU(d, column1 + i + lanes), b1), d, column1 + i + lanes);
      hn::StoreU(hn::Sub(hn::LoadU(d, column2 + i), a2), d, column2 + i);
      hn::StoreU(hn::Sub(hn::LoadU(d, column2 + i + lanes), b2), d, column2 + i + lanes);
      hn::StoreU(hn::Sub(hn::LoadU(d, column3 + i), a3), d, column3 + i);
      hn::StoreU(hn::Sub(hn::LoadU(d, column3 + i + lanes), b3), d, column3 + i + lanes);
    }
    for (; i < n; ++i) {
      for (std::size_t c = 0; c < kColumns; ++c) scalar_entry(i, j0 + c);
    }
  }
  for (std::size_t j = j0; j < last; ++j) {
    for (std::size_t i = j; i < n; ++i) scalar_entry(i, j);
  }
}

// Copies columns [first, last) of the lower triangle onto the upper one. Below the diagonal block, pairs
// of rows of pairs of columns go through two vectors of two: each vector of P(i..i+1, j) comes down a
// column and, interleaved with its neighbour column's, lands as P(j..j+1, i) along a column, so that
// loads and stores are both contiguous (an entry-by-entry transpose stores ldp doubles apart).
void MirrorLowerColumns(double* p, std::size_t n, std::size_t ldp, std::size_t first, std::size_t last) {
  const auto at = [&](std::size_t i, std::size_t j) -> double& { return p[i + j * ldp]; };
  for (std::size_t j = first; j < last; ++j) {
    for (std::size_t i = j + 1; i < last; ++i) at(j, i) = at(i, j);
  }
  std::size_t i = last;
#if HWY_TARGET != HWY_SCALAR  // which has vectors of one lane and no interleaving
  {
    const hn::FixedTag<double, 2> d;
    for (; i + 2 <= n; i += 2) {
      std::size_t j = first;
      for (; j + 2 <= last; j += 2) {
        const auto left = hn::LoadU(d, &at(i, j));       // P(i, j), P(i + 1, j)
        const auto right = hn::LoadU(d, &at(i, j + 1));  // P(i, j + 1), P(i + 1, j + 1)
        hn::StoreU(hn::InterleaveLower(d, left, right), d, &at(j, i));
        hn::StoreU(hn::InterleaveUpper(d, left, right), d, &at(j, i + 1));
      }
      for (; j < last; ++j) {
        at(j, i) = at(i, j);
        at(j, i + 1) = at(i + 1, j);
      }
    }
  }
#endif
  for (; i < n; ++i) {
    for (std::size_t j = first; j < last; ++j) at(j, i) = at(i, j);
  }
}

}  // namespace kazeslam::slam::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace kazeslam::slam::kernels {

HWY_EXPORT(SubtractGram);
HWY_EXPORT(MirrorLowerColumns);

void mirror_lower_columns(double* p, std::size_t n, std::size_t ldp, std::size_t first, std::size_t last) {
  HWY_DYNAMIC_DISPATCH(MirrorLowerColumns)(p, n, ldp, first, last);
}

void subtract_gram(double* p, std::size_t n, std::size_t ldp, const double* w, std::size_t k, std::size_t ldw) {
  // Blocks of columns are independent and each entry is summed the same way whatever the split, so the
  // result does not depend on the thread count. A block's mirror writes only rows of its own columns
  // above the diagonal, which no other block reads or writes. Isolated: a caller waiting here takes no
  // other work of its arena (a detection beside the filter).
  constexpr std::size_t kBlockColumns = 16;  // a multiple of the kernel's four
  const std::size_t blocks = (n + kBlockColumns - 1) / kBlockColumns;
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t block = range.begin(); block < range.end(); ++block) {
        const std::size_t first = block * kBlockColumns;
        const std::size_t last = std::min(n, first + kBlockColumns);
        HWY_DYNAMIC_DISPATCH(SubtractGram)(p, n, ldp, w, k, ldw, first, last);
        mirror_lower_columns(p, n, ldp, first, last);  // while the block is in cache
      }
    });
  });
}

}  // namespace kazeslam::slam::kernels
#endif
