// Feature life-cycle in the state: initialisation of an inverse-depth feature from a pixel with the
// covariance augmentation (Jacobians of the new feature with respect to the camera pose and the pixel),
// and the conversion to a Euclidean point once its linearity index is small (Civera et al. 2008).
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/inverse_depth.hpp"
#include "kazeslam/slam/state.hpp"

namespace kazeslam::slam {

// The prior on a new feature's inverse depth, in inverse map length units. The defaults are those of
// Civera's MATLAB code (rho 1, std 1; reference.md section 2): a monocular map has no scale of its own,
// and this prior's 95% interval (-1, 3) covers every depth beyond 1/3 unit, so the map unit is roughly the
// depth of the first features. The 2008 paper's 0.1 with std 0.5 is the same shape in a 10x larger unit.
struct InverseDepthPrior {
  double rho = 1.0;
  double rho_std = 1.0;

  void validate() const;  // throws std::invalid_argument unless rho is finite and rho_std finite and positive
};

struct NewInverseDepthFeature {
  InverseDepthVector parameters;                                  // (r, theta, phi, rho)
  Eigen::Matrix<double, 6, camera_block::pose_size> d_pose;       // d parameters / d (r, q)
  Eigen::Matrix<double, 6, 2> d_pixel;                            // d parameters / d pixel
  Eigen::Vector3d ray_world = Eigen::Vector3d::Zero();            // unit ray through the pixel
};

// The feature seen at `pixel` from the camera (r, q) of `camera_state`, with inverse depth `rho`. Nothing
// when the pixel cannot be undistorted.
std::optional<NewInverseDepthFeature> inverse_depth_from_pixel(const CameraVector& camera_state, const Eigen::Vector2d& pixel,
                                                               const PinholeCamera& camera, double rho);

// Adds that feature to the state: cross covariance J_pose P_pose,all and own covariance
// J_pose P_pose J_pose^T + J_pixel R J_pixel^T + rho_std^2 on rho (R = pixel_variance * I).
std::optional<FeatureId> add_inverse_depth_feature(FilterState& state, const Eigen::Vector2d& pixel,
                                                   const PinholeCamera& camera, const InverseDepthPrior& prior,
                                                   double pixel_variance, std::uint64_t cycle);
// The same for several pixels, one after another (each new feature's covariance includes the ones added
// before it) but with one growth of the state (FilterState::add_features): an id per pixel, nothing
// for a pixel that cannot be undistorted.
std::vector<std::optional<FeatureId>> add_inverse_depth_features(FilterState& state,
                                                                 std::span<const Eigen::Vector2d> pixels,
                                                                 const PinholeCamera& camera,
                                                                 const InverseDepthPrior& prior,
                                                                 double pixel_variance, std::uint64_t cycle);

// L = 4 sigma_d |cos(alpha)| / d with sigma_d = sigma_rho / rho^2, d the distance from the current camera
// to the point and alpha the angle between the feature's ray and the ray from the current camera. Infinity
// for rho <= 0 (no point to convert to) and for Euclidean features.
double linearity_index(const FilterState& state, const FeatureSlot& slot);

// Replaces an inverse-depth feature by its Euclidean point, P transformed by d point / d parameters.
void convert_to_xyz(FilterState& state, FeatureId id);

}  // namespace kazeslam::slam
