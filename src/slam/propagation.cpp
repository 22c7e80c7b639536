// Constant-velocity prediction with analytic Jacobians (checked numerically in tests/slam/test_jacobians.cpp).
#include "kazeslam/slam/propagation.hpp"

#include <cmath>
#include <stdexcept>

namespace kazeslam::slam {

namespace cb = camera_block;

void ProcessNoise::validate() const {
  if (!(std::isfinite(linear_acceleration_std) && linear_acceleration_std >= 0.0 &&
        std::isfinite(angular_acceleration_std) && angular_acceleration_std >= 0.0)) {
    throw std::invalid_argument("process noise: acceleration standard deviations must be finite and non-negative");
  }
}

CameraPrediction predict_camera(const CameraVector& camera, double dt, const ProcessNoise& noise) {
  const Eigen::Vector3d r = camera.segment<3>(cb::position);
  const Quaternion q = camera.segment<4>(cb::orientation);
  const Eigen::Vector3d v = camera.segment<3>(cb::velocity);
  const Eigen::Vector3d w = camera.segment<3>(cb::angular_velocity);

  Eigen::Matrix<double, 4, 3> d_increment_d_rotation;
  const Quaternion increment = quaternion_from_rotation_vector(w * dt, &d_increment_d_rotation);

  CameraPrediction out;
  out.camera.segment<3>(cb::position) = r + v * dt;
  out.camera.segment<4>(cb::orientation) = multiply(q, increment);
  out.camera.segment<3>(cb::velocity) = v;
  out.camera.segment<3>(cb::angular_velocity) = w;

  // d q' / d w = L(q) d increment / d (w dt) * dt; the same block maps the angular impulse Omega.
  const Eigen::Matrix<double, 4, 3> d_orientation_d_w = left_product_matrix(q) * d_increment_d_rotation * dt;
  auto& f = out.jacobian;
  f.setIdentity();
  f.block<3, 3>(cb::position, cb::velocity) = Eigen::Matrix3d::Identity() * dt;
  f.block<4, 4>(cb::orientation, cb::orientation) = right_product_matrix(increment);
  f.block<4, 3>(cb::orientation, cb::angular_velocity) = d_orientation_d_w;

  Eigen::Matrix<double, cb::size, 6> g = Eigen::Matrix<double, cb::size, 6>::Zero();
  g.block<3, 3>(cb::position, 0) = Eigen::Matrix3d::Identity() * dt;
  g.block<3, 3>(cb::velocity, 0) = Eigen::Matrix3d::Identity();
  g.block<4, 3>(cb::orientation, 3) = d_orientation_d_w;
  g.block<3, 3>(cb::angular_velocity, 3) = Eigen::Matrix3d::Identity();
  const double linear_impulse_var = std::pow(noise.linear_acceleration_std * dt, 2);
  const double angular_impulse_var = std::pow(noise.angular_acceleration_std * dt, 2);
  Eigen::Matrix<double, 6, 1> impulse_variances;
  impulse_variances << Eigen::Vector3d::Constant(linear_impulse_var), Eigen::Vector3d::Constant(angular_impulse_var);
  out.noise = g * impulse_variances.asDiagonal() * g.transpose();
  return out;
}

void propagate(FilterState& state, double dt, const ProcessNoise& noise) {
  const CameraPrediction prediction = predict_camera(state.camera(), dt, noise);
  state.mean().head<cb::size>() = prediction.camera;
  auto p = state.covariance();
  const auto& f = prediction.jacobian;
  const Eigen::Matrix<double, cb::size, cb::size> camera_block_covariance =
      f * p.topLeftCorner<cb::size, cb::size>() * f.transpose() + prediction.noise;
  // The two products round differently on either side of the diagonal; keep the block exactly symmetric.
  p.topLeftCorner<cb::size, cb::size>() = 0.5 * (camera_block_covariance + camera_block_covariance.transpose());
  const Eigen::Index features = state.dimension() - cb::size;
  if (features == 0) return;
  const Eigen::MatrixXd cross = f * p.topRightCorner(cb::size, features);
  p.topRightCorner(cb::size, features) = cross;
  p.bottomLeftCorner(features, cb::size) = cross.transpose();
}

}  // namespace kazeslam::slam
