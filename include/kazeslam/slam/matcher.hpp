// Data association, as an interface: the tracker tells a matcher which features exist (and how they looked
// when initialised) and asks it, per frame, where each predicted feature is. The default is active search
// of warped patches (patches.hpp); tests plug in known correspondences.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "kazeslam/slam/state.hpp"

namespace kazeslam::slam {

// A camera pose in the world: x_world = rotation * x_camera + position.
struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

CameraPose camera_pose(const FilterState& state);

// One predicted feature to look for.
struct SearchRequest {
  FeatureId id = 0;
  Eigen::Vector2d predicted_pixel = Eigen::Vector2d::Zero();
  Eigen::Matrix2d innovation_covariance = Eigen::Matrix2d::Identity();  // px^2
  double gate_chi2 = 0.0;  // search where nu^T S^-1 nu < gate_chi2
  // The feature's point (X, w) meaning X / w: w = rho for inverse depth (0: at infinity), 1 for XYZ.
  Eigen::Vector4d point_world = Eigen::Vector4d(0, 0, 0, 1);
};

class FeatureMatcher {
 public:
  virtual ~FeatureMatcher() = default;

  // A feature was initialised from `keypoint` of `image` (grey 8-bit) seen from `pose`, along the unit
  // world ray `ray_world`.
  virtual void add_feature(FeatureId id, const cv::KeyPoint& keypoint, const Eigen::Vector3d& ray_world,
                           const CameraPose& pose, const cv::Mat& image) = 0;
  virtual void remove_feature(FeatureId id) = 0;
  virtual void remove_all_features() = 0;

  // Where the feature is in `image` (grey 8-bit), seen from the predicted `pose`; nothing when it is not
  // found. The tracker discards answers outside the request's gate, and asks for a frame's features
  // concurrently: find() must not change the matcher.
  virtual std::optional<Eigen::Vector2d> find(const SearchRequest& request, const CameraPose& pose,
                                              const cv::Mat& image) const = 0;
};

}  // namespace kazeslam::slam
