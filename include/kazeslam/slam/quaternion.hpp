// Hamilton quaternions q = (w, x, y, z) as the filter state stores them (Civera's convention: q^{WC} turns
// camera-frame vectors into world-frame ones), and the analytic Jacobians of the operations the filter uses.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kazeslam::slam {

using Quaternion = Eigen::Vector4d;  // (w, x, y, z)

// The rotation matrix of a unit quaternion. For any q the formula used is the homogeneous one
// (w^2 + x^2 - y^2 - z^2, ...), which the Jacobians below differentiate.
Eigen::Matrix3d rotation_matrix(const Quaternion& q);

// p * q (Hamilton product) and its two linear forms: p * q = left_product_matrix(p) q = right_product_matrix(q) p.
Quaternion multiply(const Quaternion& p, const Quaternion& q);
Eigen::Matrix4d left_product_matrix(const Quaternion& p);
Eigen::Matrix4d right_product_matrix(const Quaternion& q);

// The rotation by the angle |v| about v / |v|; with `jacobian`, d q / d v (4x3), continuous at v = 0.
Quaternion quaternion_from_rotation_vector(const Eigen::Vector3d& v, Eigen::Matrix<double, 4, 3>* jacobian = nullptr);

// d (R(q) v) / d q and d (R(q)^T v) / d q, 3x4.
Eigen::Matrix<double, 3, 4> rotate_jacobian(const Quaternion& q, const Eigen::Vector3d& v);
Eigen::Matrix<double, 3, 4> rotate_transposed_jacobian(const Quaternion& q, const Eigen::Vector3d& v);

// d (q / |q|) / d q.
Eigen::Matrix4d normalisation_jacobian(const Quaternion& q);

Eigen::Quaterniond to_eigen(const Quaternion& q);
Quaternion from_eigen(const Eigen::Quaterniond& q);

}  // namespace kazeslam::slam
