// The inverse-depth parametrisation (Civera, Davison, Montiel 2008): a feature is the anchor x y z (the
// camera centre that first saw it), the azimuth theta and elevation phi of its ray in the world frame, and
// the inverse distance rho along the ray. Here are the ray, the point and the angles of a direction, with
// their Jacobians.
#pragma once

#include <Eigen/Core>

namespace kazeslam::slam {

using InverseDepthVector = Eigen::Matrix<double, 6, 1>;

// m(theta, phi) = (cos(phi) sin(theta), -sin(phi), cos(phi) cos(theta)); with `jacobian`, d m / d (theta, phi).
Eigen::Vector3d inverse_depth_ray(double theta, double phi, Eigen::Matrix<double, 3, 2>* jacobian = nullptr);

// (theta, phi) of a (not necessarily unit) direction d: theta = atan2(dx, dz), phi = atan2(-dy, |(dx, dz)|);
// with `jacobian`, d (theta, phi) / d d. Undefined (NaN Jacobian) along the vertical axis dx = dz = 0.
Eigen::Vector2d ray_angles(const Eigen::Vector3d& direction, Eigen::Matrix<double, 2, 3>* jacobian = nullptr);

// The Euclidean point anchor + m / rho; with `jacobian`, d point / d parameters (3x6). rho must not be 0.
Eigen::Vector3d inverse_depth_point(const InverseDepthVector& feature, Eigen::Matrix<double, 3, 6>* jacobian = nullptr);

}  // namespace kazeslam::slam
