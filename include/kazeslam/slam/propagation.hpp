// The constant-velocity motion model (Davison's MonoSLAM, Civera et al. 2010): prediction of the camera,
// its analytic Jacobian, the process noise of random linear and angular accelerations, and the covariance
// update that touches only the camera block and the camera-feature cross terms.
#pragma once

#include <Eigen/Core>

#include "kazeslam/slam/state.hpp"

namespace kazeslam::slam {

// Time is counted in ticks: dt = 1 tick in Civera's reference (one frame), and the tracker converts
// timestamps with its tick length (1/30 s by default), so a dropped frame predicts over 2 ticks.
// Each step adds velocity impulses V = a dt and Omega = alpha dt with a, alpha zero-mean Gaussian of these
// standard deviations per axis, constant over the step: length units / tick^2 and rad / tick^2. The
// reference value 0.007 per frame^2 at 30 Hz is 0.007 * 30^2 = 6.3 m/s^2 and rad/s^2 with metre units.
struct ProcessNoise {
  double linear_acceleration_std = 0.007;
  double angular_acceleration_std = 0.007;

  void validate() const;  // throws std::invalid_argument unless both are finite and non-negative
};

struct CameraPrediction {
  CameraVector camera;                                               // f(x, 0)
  Eigen::Matrix<double, camera_block::size, camera_block::size> jacobian;  // d f / d x
  Eigen::Matrix<double, camera_block::size, camera_block::size> noise;     // G Q G^T, G = d f / d (V, Omega)
};

// r + (v + V) dt,  q * quat((w + Omega) dt),  v + V,  w + Omega.
CameraPrediction predict_camera(const CameraVector& camera, double dt, const ProcessNoise& noise);

// Predicts the state over dt ticks: camera mean, P_cc <- F P_cc F^T + Q, P_cf <- F P_cf; the features and
// their covariance are unchanged, so the work is O(n) beyond that block.
void propagate(FilterState& state, double dt, const ProcessNoise& noise);

}  // namespace kazeslam::slam
