// Predicted measurements with analytic Jacobians (checked numerically in tests/slam/test_jacobians.cpp),
// gating, and the sparse EKF update.
#include "kazeslam/slam/measurement.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "kazeslam/slam/inverse_depth.hpp"
#include "slam/covariance_kernels.hpp"

namespace kazeslam::slam {

namespace cb = camera_block;

namespace {

// h^C and its Jacobians with respect to (r, q) (3x7) and the feature (3 x size, in a 3x6 block).
struct CameraFramePoint {
  Eigen::Vector3d point;
  Eigen::Matrix<double, 3, cb::pose_size> d_pose;
  Eigen::Matrix<double, 3, 6> d_feature;
};

CameraFramePoint camera_frame_point_with_jacobians(const Eigen::VectorXd& mean, const FeatureSlot& slot) {
  const Eigen::Vector3d r = mean.segment<3>(cb::position);
  const Quaternion q = mean.segment<4>(cb::orientation);
  const Eigen::Matrix3d rotation_t = rotation_matrix(q).transpose();
  CameraFramePoint out;
  out.d_feature.setZero();
  if (slot.kind == FeatureKind::InverseDepth) {
    const InverseDepthVector y = mean.segment<6>(slot.offset);
    const double rho = y[5];
    Eigen::Matrix<double, 3, 2> d_ray;
    const Eigen::Vector3d ray = inverse_depth_ray(y[3], y[4], &d_ray);
    const Eigen::Vector3d anchor_offset = y.head<3>() - r;
    const Eigen::Vector3d world = rho * anchor_offset + ray;
    out.point = rotation_t * world;
    out.d_pose.leftCols<3>() = -rho * rotation_t;
    out.d_pose.rightCols<4>() = rotate_transposed_jacobian(q, world);
    out.d_feature.leftCols<3>() = rho * rotation_t;
    out.d_feature.middleCols<2>(3) = rotation_t * d_ray;
    out.d_feature.col(5) = rotation_t * anchor_offset;
  } else {
    const Eigen::Vector3d world = mean.segment<3>(slot.offset) - r;
    out.point = rotation_t * world;
    out.d_pose.leftCols<3>() = -rotation_t;
    out.d_pose.rightCols<4>() = rotate_transposed_jacobian(q, world);
    out.d_feature.leftCols<3>() = rotation_t;
  }
  return out;
}

// H P H^T of one measurement from the four blocks of P that H touches, at the feature's fixed size.
template <int FeatureSize>
Eigen::Matrix2d projected_covariance(const Eigen::Ref<const Eigen::MatrixXd>& p, const MeasurementPrediction& h) {
  const Eigen::Matrix<double, 2, FeatureSize> hf = h.feature_jacobian.leftCols<FeatureSize>();
  const Eigen::Matrix2d cross =
      h.camera_jacobian * p.block<cb::pose_size, FeatureSize>(0, h.feature_offset) * hf.transpose();
  const Eigen::Matrix2d s = h.camera_jacobian * p.topLeftCorner<cb::pose_size, cb::pose_size>() *
                                h.camera_jacobian.transpose() +
                            cross + cross.transpose() +
                            hf * p.block<FeatureSize, FeatureSize>(h.feature_offset, h.feature_offset) * hf.transpose();
  return 0.5 * (s + s.transpose());
}

// The camera blocks of all H stacked (2m x 7): their products with P are single matrix products.
Eigen::Matrix<double, Eigen::Dynamic, cb::pose_size> stacked_camera_jacobians(std::span<const Match> matches) {
  Eigen::Matrix<double, Eigen::Dynamic, cb::pose_size> hc(2 * static_cast<Eigen::Index>(matches.size()), cb::pose_size);
  for (std::size_t j = 0; j < matches.size(); ++j) hc.middleRows<2>(2 * static_cast<Eigen::Index>(j)) = matches[j].prediction.camera_jacobian;
  return hc;
}

// Runs `add.template operator()<Size>()` with the feature's parameter count as a compile-time constant,
// so that the small products below get fixed-size kernels.
template <typename Add>
void with_feature_size(const MeasurementPrediction& h, Add&& add) {
  if (h.feature_size == parameter_count(FeatureKind::InverseDepth)) {
    add.template operator()<6>();
  } else {
    add.template operator()<3>();
  }
}

// P H^T (n x 2m) from the two non-zero blocks of each measurement's H.
Eigen::MatrixXd covariance_times_jacobian_transpose(const Eigen::Ref<const Eigen::MatrixXd>& p, std::span<const Match> matches,
                                                    const Eigen::Matrix<double, Eigen::Dynamic, cb::pose_size>& hc) {
  Eigen::MatrixXd pht(p.rows(), hc.rows());
  pht.noalias() = p.leftCols<cb::pose_size>() * hc.transpose();
  for (std::size_t j = 0; j < matches.size(); ++j) {
    const MeasurementPrediction& h = matches[j].prediction;
    const Eigen::Index column = 2 * static_cast<Eigen::Index>(j);
    with_feature_size(h, [&]<int Size>() {
      pht.middleCols<2>(column).noalias() +=
          p.middleCols<Size>(h.feature_offset) * h.feature_jacobian.leftCols<Size>().transpose();
    });
  }
  return pht;
}

// S = H (P H^T) + R, reading only the rows of P H^T that each H touches.
Eigen::MatrixXd innovation_covariance(std::span<const Match> matches, const Eigen::MatrixXd& pht,
                                      const Eigen::Matrix<double, Eigen::Dynamic, cb::pose_size>& hc,
                                      double pixel_variance) {
  Eigen::MatrixXd s(pht.cols(), pht.cols());
  s.noalias() = hc * pht.topRows<cb::pose_size>();
  for (std::size_t j = 0; j < matches.size(); ++j) {
    const MeasurementPrediction& h = matches[j].prediction;
    const Eigen::Index row = 2 * static_cast<Eigen::Index>(j);
    with_feature_size(h, [&]<int Size>() {
      s.middleRows<2>(row).noalias() += h.feature_jacobian.leftCols<Size>() * pht.middleRows<Size>(h.feature_offset);
    });
  }
  s = 0.5 * (s + s.transpose()).eval();
  s.diagonal().array() += pixel_variance;
  return s;
}

Eigen::VectorXd stacked_innovation(std::span<const Match> matches) {
  Eigen::VectorXd nu(2 * static_cast<Eigen::Index>(matches.size()));
  for (std::size_t j = 0; j < matches.size(); ++j) nu.segment<2>(2 * static_cast<Eigen::Index>(j)) = matches[j].innovation();
  return nu;
}

void normalise_quaternion_of(Eigen::VectorXd& mean) {
  mean.segment<4>(cb::orientation).normalize();
}

}  // namespace

Eigen::Vector4d homogeneous_world_point(const Eigen::VectorXd& mean, const FeatureSlot& slot) {
  if (slot.kind == FeatureKind::Xyz) {
    Eigen::Vector4d point;
    point << mean.segment<3>(slot.offset), 1.0;
    return point;
  }
  const double rho = mean[slot.offset + 5];
  Eigen::Vector4d point;
  point << rho * mean.segment<3>(slot.offset) + inverse_depth_ray(mean[slot.offset + 3], mean[slot.offset + 4]), rho;
  return point;
}

Eigen::Vector3d camera_frame_point(const Eigen::VectorXd& mean, const FeatureSlot& slot) {
  // R^T (X - w r) is rho R^T (anchor - r) + R^T m for inverse depth and R^T (p - r) for a point.
  const Eigen::Vector4d point = homogeneous_world_point(mean, slot);
  const Eigen::Matrix3d rotation_t = rotation_matrix(mean.segment<4>(cb::orientation)).transpose();
  return rotation_t * (point.head<3>() - point[3] * mean.segment<3>(cb::position));
}

std::optional<Eigen::Vector2d> predict_pixel(const Eigen::VectorXd& mean, const FeatureSlot& slot, const PinholeCamera& camera) {
  return camera.project(camera_frame_point(mean, slot));
}

std::optional<MeasurementPrediction> predict_measurement(const FilterState& state, const FeatureSlot& slot,
                                                         const PinholeCamera& camera, double pixel_variance) {
  const CameraFramePoint h = camera_frame_point_with_jacobians(state.mean(), slot);
  Eigen::Matrix<double, 2, 3> d_pixel;
  const std::optional<Eigen::Vector2d> pixel = camera.project(h.point, &d_pixel);
  if (!pixel) return std::nullopt;

  MeasurementPrediction out;
  out.id = slot.id;
  out.feature_offset = slot.offset;
  out.feature_size = slot.size();
  out.pixel = *pixel;
  out.camera_jacobian.noalias() = d_pixel * h.d_pose;
  out.feature_jacobian.noalias() = d_pixel * h.d_feature;

  out.innovation_covariance = slot.kind == FeatureKind::InverseDepth
                                  ? projected_covariance<6>(state.covariance(), out)
                                  : projected_covariance<3>(state.covariance(), out);
  out.innovation_covariance.diagonal().array() += pixel_variance;
  return out;
}

double squared_mahalanobis(const Eigen::Matrix2d& s, const Eigen::Vector2d& innovation) {
  const Eigen::LLT<Eigen::Matrix2d> llt(s);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return innovation.dot(llt.solve(innovation));
}

GateEllipse gate_ellipse(const Eigen::Vector2d& centre, const Eigen::Matrix2d& s, double chi2) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(s);
  const Eigen::Vector2d eigenvalues = solver.eigenvalues().cwiseMax(0.0);  // ascending
  GateEllipse out;
  out.centre = centre;
  out.semi_axes = {std::sqrt(chi2 * eigenvalues[1]), std::sqrt(chi2 * eigenvalues[0])};
  const Eigen::Vector2d major = solver.eigenvectors().col(1);
  out.angle = std::atan2(major.y(), major.x());
  out.half_extent = {std::sqrt(chi2 * std::max(s(0, 0), 0.0)), std::sqrt(chi2 * std::max(s(1, 1), 0.0))};
  return out;
}

bool ekf_mean_update(const FilterState& state, std::span<const Match> matches, double pixel_variance,
                     Eigen::VectorXd& mean_out) {
  const auto hc = stacked_camera_jacobians(matches);
  const Eigen::MatrixXd pht = covariance_times_jacobian_transpose(state.covariance(), matches, hc);
  const Eigen::LLT<Eigen::MatrixXd> llt(innovation_covariance(matches, pht, hc, pixel_variance));
  if (llt.info() != Eigen::Success) return false;
  mean_out = state.mean();
  mean_out.noalias() += pht * llt.solve(stacked_innovation(matches));
  normalise_quaternion_of(mean_out);
  return mean_out.allFinite();
}

bool ekf_update(FilterState& state, std::span<const Match> matches, double pixel_variance) {
  if (matches.empty()) return true;
  auto p = state.covariance();
  const auto hc = stacked_camera_jacobians(matches);
  // P H^T, then W in its place once S is made from it.
  Eigen::MatrixXd w = covariance_times_jacobian_transpose(p, matches, hc);
  const Eigen::LLT<Eigen::MatrixXd> llt(innovation_covariance(matches, w, hc, pixel_variance));
  if (llt.info() != Eigen::Success) return false;
  // With S = L L^T and W = P H^T L^-T: K nu = W (L^-1 nu) and K S K^T = W W^T, a symmetric rank-2m update
  // (the run-time dispatched kernel: it is most of the frame's arithmetic).
  llt.matrixU().solveInPlace<Eigen::OnTheRight>(w);
  Eigen::VectorXd whitened = stacked_innovation(matches);
  llt.matrixL().solveInPlace(whitened);
  const Eigen::VectorXd increment = w * whitened;
  if (!increment.allFinite() || !w.allFinite()) return false;
  state.mean() += increment;
  kernels::subtract_gram(p.data(), static_cast<std::size_t>(p.rows()), static_cast<std::size_t>(p.outerStride()),
                         w.data(), static_cast<std::size_t>(w.cols()), static_cast<std::size_t>(w.outerStride()));
  normalise_orientation(state);
  return true;
}

void normalise_orientation(FilterState& state) {
  const Quaternion q = state.orientation();
  const Eigen::Matrix4d j = normalisation_jacobian(q);
  auto p = state.covariance();
  Eigen::MatrixXd rows = j * p.middleRows<4>(cb::orientation);
  const Eigen::Matrix4d block = rows.middleCols<4>(cb::orientation) * j.transpose();
  rows.middleCols<4>(cb::orientation) = 0.5 * (block + block.transpose());
  p.middleRows<4>(cb::orientation) = rows;
  p.middleCols<4>(cb::orientation) = rows.transpose();
  state.mean().segment<4>(cb::orientation) = q / q.norm();
}

}  // namespace kazeslam::slam
