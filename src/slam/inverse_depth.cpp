// Inverse-depth ray, point and angles with hand-derived Jacobians (checked in tests/slam/test_jacobians.cpp).
#include "kazeslam/slam/inverse_depth.hpp"

#include <cmath>

namespace kazeslam::slam {

Eigen::Vector3d inverse_depth_ray(double theta, double phi, Eigen::Matrix<double, 3, 2>* jacobian) {
  const double st = std::sin(theta), ct = std::cos(theta);
  const double sp = std::sin(phi), cp = std::cos(phi);
  if (jacobian) {
    *jacobian << cp * ct, -sp * st,  //
        0.0, -cp,                    //
        -cp * st, -sp * ct;
  }
  return {cp * st, -sp, cp * ct};
}

Eigen::Vector2d ray_angles(const Eigen::Vector3d& direction, Eigen::Matrix<double, 2, 3>* jacobian) {
  const double x = direction.x(), y = direction.y(), z = direction.z();
  const double horizontal_sq = x * x + z * z;
  const double horizontal = std::sqrt(horizontal_sq);
  if (jacobian) {
    // d atan2(a, b) = (b da - a db) / (a^2 + b^2).
    const double norm_sq = horizontal_sq + y * y;
    *jacobian << z / horizontal_sq, 0.0, -x / horizontal_sq,  //
        y * x / (horizontal * norm_sq), -horizontal / norm_sq, y * z / (horizontal * norm_sq);
  }
  return {std::atan2(x, z), std::atan2(-y, horizontal)};
}

Eigen::Vector3d inverse_depth_point(const InverseDepthVector& feature, Eigen::Matrix<double, 3, 6>* jacobian) {
  Eigen::Matrix<double, 3, 2> d_ray;
  const Eigen::Vector3d ray = inverse_depth_ray(feature[3], feature[4], &d_ray);
  const double rho = feature[5];
  if (jacobian) {
    jacobian->leftCols<3>().setIdentity();
    jacobian->middleCols<2>(3) = d_ray / rho;
    jacobian->col(5) = -ray / (rho * rho);
  }
  return feature.head<3>() + ray / rho;
}

}  // namespace kazeslam::slam
