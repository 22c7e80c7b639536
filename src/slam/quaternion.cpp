// Quaternion algebra with Jacobians; every formula is differentiated by hand and checked numerically in
// tests/slam/test_jacobians.cpp.
#include "kazeslam/slam/quaternion.hpp"

#include <cmath>

namespace kazeslam::slam {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// R(w, u) v = (w^2 - u.u) v + 2 (u.v) u + 2 w (u x v); `sign` = -1 gives R^T v, the rotation by (w, -u).
Eigen::Matrix<double, 3, 4> rotate_jacobian_signed(const Quaternion& q, const Eigen::Vector3d& v, double sign) {
  const double w = q[0];
  const Eigen::Vector3d u = sign * q.tail<3>();
  Eigen::Matrix<double, 3, 4> j;
  j.col(0) = 2.0 * w * v + 2.0 * u.cross(v);
  // d/du of the three terms, then the chain rule through u = sign * (x, y, z).
  const Eigen::Matrix3d d_du = -2.0 * v * u.transpose() + 2.0 * u.dot(v) * Eigen::Matrix3d::Identity() +
                               2.0 * u * v.transpose() - 2.0 * w * skew(v);
  j.rightCols<3>() = sign * d_du;
  return j;
}

}  // namespace

Eigen::Matrix3d rotation_matrix(const Quaternion& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d r;
  r << w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x),    //
      2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z;
  return r;
}

Eigen::Matrix4d left_product_matrix(const Quaternion& p) {
  const double w = p[0], x = p[1], y = p[2], z = p[3];
  Eigen::Matrix4d m;
  m << w, -x, -y, -z,  //
      x, w, -z, y,     //
      y, z, w, -x,     //
      z, -y, x, w;
  return m;
}

Eigen::Matrix4d right_product_matrix(const Quaternion& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix4d m;
  m << w, -x, -y, -z,  //
      x, w, z, -y,     //
      y, -z, w, x,     //
      z, y, -x, w;
  return m;
}

Quaternion multiply(const Quaternion& p, const Quaternion& q) { return left_product_matrix(p) * q; }

Quaternion quaternion_from_rotation_vector(const Eigen::Vector3d& v, Eigen::Matrix<double, 4, 3>* jacobian) {
  const double angle = v.norm();
  const double half = 0.5 * angle;
  // Below this angle the first-order forms are exact to double precision (the next terms are O(angle^2)).
  constexpr double kSmallAngle = 1e-8;
  if (angle < kSmallAngle) {
    if (jacobian) {
      jacobian->row(0) = -0.25 * v.transpose();
      jacobian->bottomRows<3>() = 0.5 * Eigen::Matrix3d::Identity();
    }
    return {1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()};
  }
  const double s = std::sin(half);
  const double c = std::cos(half);
  const Eigen::Vector3d axis = v / angle;
  if (jacobian) {
    jacobian->row(0) = -0.5 * s * axis.transpose();
    jacobian->bottomRows<3>() = 0.5 * c * axis * axis.transpose() +
                                (s / angle) * (Eigen::Matrix3d::Identity() - axis * axis.transpose());
  }
  return {c, s * axis.x(), s * axis.y(), s * axis.z()};
}

Eigen::Matrix<double, 3, 4> rotate_jacobian(const Quaternion& q, const Eigen::Vector3d& v) {
  return rotate_jacobian_signed(q, v, 1.0);
}

Eigen::Matrix<double, 3, 4> rotate_transposed_jacobian(const Quaternion& q, const Eigen::Vector3d& v) {
  return rotate_jacobian_signed(q, v, -1.0);
}

Eigen::Matrix4d normalisation_jacobian(const Quaternion& q) {
  const double norm = q.norm();
  return (Eigen::Matrix4d::Identity() - q * q.transpose() / (norm * norm)) / norm;
}

Eigen::Quaterniond to_eigen(const Quaternion& q) { return {q[0], q[1], q[2], q[3]}; }

Quaternion from_eigen(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace kazeslam::slam
