// Central-difference Jacobians, the reference the analytic Jacobians of the filter are tested against.
#pragma once

#include <Eigen/Core>

namespace kazeslam::test {

// d f / d x at x for f: R^n -> R^m, by central differences with step h.
template <typename Function>
Eigen::MatrixXd numeric_jacobian(Function&& f, const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd jacobian(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd plus = x, minus = x;
    plus[i] += h;
    minus[i] -= h;
    jacobian.col(i) = (f(plus) - f(minus)) / (2.0 * h);
  }
  return jacobian;
}

// max |a - b| relative to max(1, max |b|): Jacobian entries range from 1e-3 to 1e3 (pixels per radian).
inline double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

}  // namespace kazeslam::test
