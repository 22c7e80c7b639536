// Inverse-depth initialisation with covariance augmentation, and the linearity-index conversion to XYZ.
#include "kazeslam/slam/feature_init.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace kazeslam::slam {

namespace cb = camera_block;

void InverseDepthPrior::validate() const {
  if (!std::isfinite(rho) || !(std::isfinite(rho_std) && rho_std > 0.0)) {
    throw std::invalid_argument("inverse depth prior: rho must be finite and rho_std finite and positive");
  }
}

std::optional<NewInverseDepthFeature> inverse_depth_from_pixel(const CameraVector& camera_state, const Eigen::Vector2d& pixel,
                                                               const PinholeCamera& camera, double rho) {
  Eigen::Matrix<double, 3, 2> d_ray_camera_d_pixel;
  const std::optional<Eigen::Vector3d> ray_camera = camera.back_project(pixel, &d_ray_camera_d_pixel);
  if (!ray_camera) return std::nullopt;
  const Quaternion q = camera_state.segment<4>(cb::orientation);
  const Eigen::Matrix3d rotation = rotation_matrix(q);
  const Eigen::Vector3d ray_world = rotation * *ray_camera;
  Eigen::Matrix<double, 2, 3> d_angles;
  const Eigen::Vector2d angles = ray_angles(ray_world, &d_angles);

  NewInverseDepthFeature out;
  out.parameters << camera_state.segment<3>(cb::position), angles, rho;
  out.d_pose.setZero();
  out.d_pose.topLeftCorner<3, 3>().setIdentity();
  out.d_pose.block<2, 4>(3, cb::orientation) = d_angles * rotate_jacobian(q, *ray_camera);
  out.d_pixel.setZero();
  out.d_pixel.middleRows<2>(3) = d_angles * rotation * d_ray_camera_d_pixel;
  out.ray_world = ray_world.normalized();
  return out;
}

std::optional<FeatureId> add_inverse_depth_feature(FilterState& state, const Eigen::Vector2d& pixel,
                                                   const PinholeCamera& camera, const InverseDepthPrior& prior,
                                                   double pixel_variance, std::uint64_t cycle) {
  return add_inverse_depth_features(state, std::span(&pixel, 1), camera, prior, pixel_variance, cycle)[0];
}

std::vector<std::optional<FeatureId>> add_inverse_depth_features(FilterState& state,
                                                                 std::span<const Eigen::Vector2d> pixels,
                                                                 const PinholeCamera& camera,
                                                                 const InverseDepthPrior& prior,
                                                                 double pixel_variance, std::uint64_t cycle) {
  // The features' parameters and Jacobians depend on the camera only, not on the covariance.
  std::vector<NewInverseDepthFeature> features;
  std::vector<std::size_t> pixel_of_feature;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    std::optional<NewInverseDepthFeature> feature = inverse_depth_from_pixel(state.camera(), pixels[i], camera, prior.rho);
    if (!feature || !feature->parameters.allFinite()) continue;
    features.push_back(*feature);
    pixel_of_feature.push_back(i);
  }
  const std::vector<FeatureId> ids = state.add_features(
      FeatureKind::InverseDepth, features.size(), cycle,
      [&](std::size_t i, const Eigen::Ref<const Eigen::MatrixXd>& p) {
        const NewInverseDepthFeature& feature = features[i];
        FilterState::FeatureBlocks blocks;
        blocks.parameters = feature.parameters;
        blocks.cross = feature.d_pose * p.topRows<cb::pose_size>();
        Eigen::Matrix<double, 6, 6> own = blocks.cross.leftCols<cb::pose_size>() * feature.d_pose.transpose() +
                                          pixel_variance * feature.d_pixel * feature.d_pixel.transpose();
        own = 0.5 * (own + own.transpose()).eval();
        own(5, 5) += prior.rho_std * prior.rho_std;
        blocks.own_covariance = own;
        return blocks;
      });
  std::vector<std::optional<FeatureId>> by_pixel(pixels.size());
  for (std::size_t i = 0; i < ids.size(); ++i) by_pixel[pixel_of_feature[i]] = ids[i];
  return by_pixel;
}

double linearity_index(const FilterState& state, const FeatureSlot& slot) {
  if (slot.kind != FeatureKind::InverseDepth) return std::numeric_limits<double>::infinity();
  const InverseDepthVector y = state.mean().segment<6>(slot.offset);
  const double rho = y[5];
  if (!(rho > 0.0)) return std::numeric_limits<double>::infinity();
  const double rho_std = std::sqrt(std::max(state.covariance()(slot.offset + 5, slot.offset + 5), 0.0));
  const double depth_std = rho_std / (rho * rho);
  const Eigen::Vector3d ray = inverse_depth_ray(y[3], y[4]);
  const Eigen::Vector3d from_camera = y.head<3>() + ray / rho - state.position();
  const double distance = from_camera.norm();
  const double cos_alpha = ray.dot(from_camera) / distance;
  return 4.0 * depth_std * std::abs(cos_alpha) / distance;
}

void convert_to_xyz(FilterState& state, FeatureId id) {
  const FeatureSlot* slot = state.find(id);
  if (!slot || slot->kind != FeatureKind::InverseDepth) {
    throw std::invalid_argument("convert_to_xyz: not an inverse-depth feature of the state");
  }
  Eigen::Matrix<double, 3, 6> jacobian;
  const Eigen::Vector3d point = inverse_depth_point(state.mean().segment<6>(slot->offset), &jacobian);
  state.reparametrise_feature(id, FeatureKind::Xyz, point, jacobian);
}

}  // namespace kazeslam::slam
