// Closed-form alignment of estimated positions onto ground-truth positions (Horn 1987, Umeyama 1991):
// the transform x -> scale * rotation * x + translation minimising the sum of squared position errors.
#pragma once

#include <span>

#include <Eigen/Core>

namespace kazeslam::eval {

struct SimilarityTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& point) const { return scale * (rotation * point) + translation; }
};

enum class Alignment {
  se3,   // rotation and translation (evaluate_ate.py)
  sim3,  // rotation, translation and scale (evo_ape -as), for monocular estimates
};

// Aligns `estimate[k]` onto `ground_truth[k]`. A reflection is never returned: when the best orthogonal
// matrix would be one, the rotation of the next best fit is. Throws std::invalid_argument when the lists
// differ in size, hold fewer than 3 pairs, or either set of positions is all one point or on one line
// (the rotation about that line would be undetermined).
SimilarityTransform align(std::span<const Eigen::Vector3d> estimate, std::span<const Eigen::Vector3d> ground_truth,
                          Alignment kind);

}  // namespace kazeslam::eval
