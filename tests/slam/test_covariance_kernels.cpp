// The dispatched covariance kernels against Eigen's plain product and a plain copy, for sizes around the
// vector width and the column blocks, and leading dimensions above the sizes, on every compiled
// instruction set.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <Eigen/Core>

#include "slam/covariance_kernels.hpp"
#include "support/instruction_sets.hpp"

namespace kazeslam::slam {
namespace {

void expect_subtract_gram_matches_eigen() {
  std::srand(3);  // Eigen's Random() draws from std::rand
  for (const Eigen::Index n : {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 33, 64, 313}) {
    for (const Eigen::Index k : {1, 2, 3, 50, 100}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", k = " + std::to_string(k));
      const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
      const Eigen::MatrixXd p = a * a.transpose() + Eigen::MatrixXd::Identity(n, n);
      const Eigen::MatrixXd w = Eigen::MatrixXd::Random(n, k);
      const Eigen::MatrixXd expected = p - w * w.transpose();

      // Both matrices inside larger ones, so that the leading dimensions differ from the sizes.
      Eigen::MatrixXd p_storage = Eigen::MatrixXd::Constant(n + 3, n, 7.0);
      p_storage.topRows(n) = p;
      Eigen::MatrixXd w_storage = Eigen::MatrixXd::Constant(n + 5, k, -7.0);
      w_storage.topRows(n) = w;
      kernels::subtract_gram(p_storage.data(), static_cast<std::size_t>(n), static_cast<std::size_t>(n + 3),
                             w_storage.data(), static_cast<std::size_t>(k), static_cast<std::size_t>(n + 5));

      const Eigen::MatrixXd result = p_storage.topRows(n);
      EXPECT_LE((result - expected).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + expected.cwiseAbs().maxCoeff()));
      EXPECT_TRUE(result == result.transpose());
      EXPECT_TRUE((p_storage.bottomRows(3).array() == 7.0).all()) << "rows past n are not the matrix's";
    }
  }
}

TEST(CovarianceKernels, SubtractGramMatchesEigenAndIsSymmetric) {
  test::on_every_instruction_set([](const char*) { expect_subtract_gram_matches_eigen(); });
}

// Every column range of small matrices, odd and even, inside a larger leading dimension: the upper
// triangle's rows [first, last) become the lower triangle's columns, and nothing else changes.
void expect_mirror_copies_exactly_the_columns() {
  std::srand(5);
  for (const Eigen::Index n : {1, 2, 3, 4, 5, 8, 9, 17, 33}) {
    const Eigen::MatrixXd original = Eigen::MatrixXd::Random(n + 3, n);
    for (Eigen::Index first = 0; first < n; ++first) {
      for (Eigen::Index last = first + 1; last <= n; ++last) {
        SCOPED_TRACE("n = " + std::to_string(n) + ", columns " + std::to_string(first) + ".." + std::to_string(last));
        Eigen::MatrixXd p = original;
        kernels::mirror_lower_columns(p.data(), static_cast<std::size_t>(n), static_cast<std::size_t>(n + 3),
                                      static_cast<std::size_t>(first), static_cast<std::size_t>(last));
        Eigen::MatrixXd expected = original;
        for (Eigen::Index j = first; j < last; ++j) {
          for (Eigen::Index i = j + 1; i < n; ++i) expected(j, i) = original(i, j);
        }
        EXPECT_TRUE(p == expected);
      }
    }
  }
}

TEST(CovarianceKernels, MirrorCopiesExactlyTheLowerColumns) {
  test::on_every_instruction_set([](const char*) { expect_mirror_copies_exactly_the_columns(); });
}

}  // namespace
}  // namespace kazeslam::slam
