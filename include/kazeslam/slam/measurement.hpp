// The measurement model: the predicted pixel of each feature (inverse depth and XYZ) with its analytic
// Jacobians with respect to the camera pose and the feature, the innovation covariance S per feature, the
// 95% gate, and the EKF update that uses the sparsity of H (a camera block plus one feature block per
// measurement) so that m measurements cost O(n^2 m) instead of O(n^3).
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/state.hpp"

namespace kazeslam::slam {

// The chi-square value of the 95% quantile with 2 degrees of freedom: the gate of a pixel innovation.
constexpr double kChiSquare95TwoDof = 5.9915;

struct MeasurementPrediction {
  FeatureId id = 0;
  Eigen::Index feature_offset = 0;
  Eigen::Index feature_size = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, camera_block::pose_size> camera_jacobian;  // d pixel / d (r, q)
  Eigen::Matrix<double, 2, 6> feature_jacobian;  // d pixel / d feature; the first feature_size columns
  Eigen::Matrix2d innovation_covariance;         // S = H P H^T + R
};

// A predicted feature with the pixel where it was found.
struct Match {
  MeasurementPrediction prediction;
  Eigen::Vector2d measured = Eigen::Vector2d::Zero();

  Eigen::Vector2d innovation() const { return measured - prediction.pixel; }
};

// The feature's point as (X, w), meaning X / w: (rho anchor + m, rho) for inverse depth (w = 0 is a
// point at infinity), (p, 1) for a point.
Eigen::Vector4d homogeneous_world_point(const Eigen::VectorXd& mean, const FeatureSlot& slot);

// The feature in the camera frame up to a positive scale: R^T (rho (anchor - r) + m) for inverse depth
// (the point times rho, defined also for rho = 0, a point at infinity), R^T (p - r) for a point. Projecting
// it gives the pixel, so `mean` may be any state vector with this slot's layout (a RANSAC hypothesis).
Eigen::Vector3d camera_frame_point(const Eigen::VectorXd& mean, const FeatureSlot& slot);

// The predicted pixel without Jacobians; nothing behind the camera.
std::optional<Eigen::Vector2d> predict_pixel(const Eigen::VectorXd& mean, const FeatureSlot& slot, const PinholeCamera& camera);

// The predicted pixel with its Jacobians and S (pixel_variance: R = pixel_variance * I, px^2); nothing
// behind the camera. The pixel may lie outside the image: the caller decides what is visible.
std::optional<MeasurementPrediction> predict_measurement(const FilterState& state, const FeatureSlot& slot,
                                                         const PinholeCamera& camera, double pixel_variance);

// nu^T S^-1 nu; infinity when S is not positive definite.
double squared_mahalanobis(const Eigen::Matrix2d& s, const Eigen::Vector2d& innovation);

// The ellipse nu^T S^-1 nu = chi2 around a predicted pixel: semi-axes sqrt(chi2 * eigenvalues), the angle
// of the major axis from the x axis (radians), and the half-size of its bounding box.
struct GateEllipse {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d semi_axes = Eigen::Vector2d::Zero();  // major, minor
  double angle = 0.0;
  Eigen::Vector2d half_extent = Eigen::Vector2d::Zero();
};
GateEllipse gate_ellipse(const Eigen::Vector2d& centre, const Eigen::Matrix2d& s, double chi2 = kChiSquare95TwoDof);

// The EKF update with all matches at once, linearised at the predictions they carry (which must come from
// this state): K = P H^T S^-1, x += K nu, P -= K S K^T (kept exactly symmetric), then the quaternion is
// normalised with its Jacobian applied to P. Returns false, leaving the state unchanged, when S is not
// positive definite or the increment is not finite.
bool ekf_update(FilterState& state, std::span<const Match> matches, double pixel_variance);

// Mean only: x + K nu for the matches, in `mean_out` (same layout as the state), with its quaternion
// normalised. Used for RANSAC hypotheses; false when S is not positive definite.
bool ekf_mean_update(const FilterState& state, std::span<const Match> matches, double pixel_variance,
                     Eigen::VectorXd& mean_out);

// q <- q / |q| and P <- J P J^T with J = d (q / |q|) / d q on the quaternion block.
void normalise_orientation(FilterState& state);

}  // namespace kazeslam::slam
