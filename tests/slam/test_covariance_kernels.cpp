// The dispatched covariance kernel against Eigen's plain product, for sizes around the vector width and
// the column blocks, and leading dimensions above the sizes, on every compiled instruction set.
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

}  // namespace
}  // namespace kazeslam::slam
