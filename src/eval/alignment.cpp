#include "kazeslam/eval/alignment.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace kazeslam::eval {

namespace {

// Singular values of the cross-covariance below this fraction of the points' squared magnitude are
// rounding noise: exactly coincident or collinear inputs leave them near machine epsilon times it.
constexpr double kRankTolerance = 1e-12;

Eigen::Vector3d centroid(std::span<const Eigen::Vector3d> points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

double mean_squared_norm(std::span<const Eigen::Vector3d> points) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) sum += p.squaredNorm();
  return sum / static_cast<double>(points.size());
}

}  // namespace

SimilarityTransform align(std::span<const Eigen::Vector3d> estimate, std::span<const Eigen::Vector3d> ground_truth,
                          Alignment kind) {
  if (estimate.size() != ground_truth.size()) {
    throw std::invalid_argument("alignment: " + std::to_string(estimate.size()) + " estimated positions but " +
                                std::to_string(ground_truth.size()) + " ground-truth positions");
  }
  if (estimate.size() < 3) {
    throw std::invalid_argument("alignment needs at least 3 position pairs, got " + std::to_string(estimate.size()));
  }
  const double n = static_cast<double>(estimate.size());
  const Eigen::Vector3d estimate_centroid = centroid(estimate);
  const Eigen::Vector3d ground_truth_centroid = centroid(ground_truth);

  Eigen::Matrix3d cross_covariance = Eigen::Matrix3d::Zero();  // ground truth x estimate^T
  double estimate_variance = 0.0;
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    const Eigen::Vector3d x = estimate[k] - estimate_centroid;
    cross_covariance += (ground_truth[k] - ground_truth_centroid) * x.transpose();
    estimate_variance += x.squaredNorm();
  }
  cross_covariance /= n;
  estimate_variance /= n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross_covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d singular = svd.singularValues();  // descending
  const double magnitude = std::sqrt(mean_squared_norm(estimate) * mean_squared_norm(ground_truth));
  if (!(singular(0) > kRankTolerance * magnitude)) {
    throw std::invalid_argument("alignment: the estimated or the ground-truth positions are all the same point");
  }
  if (!(singular(1) > kRankTolerance * magnitude)) {
    throw std::invalid_argument(
        "alignment: the estimated or the ground-truth positions lie on one line, so the rotation about it is "
        "undetermined");
  }

  // Umeyama's correction: flip the weakest axis when U V^T would be a reflection.
  Eigen::Vector3d signs = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) signs(2) = -1.0;

  SimilarityTransform transform;
  transform.rotation = svd.matrixU() * signs.asDiagonal() * svd.matrixV().transpose();
  if (kind == Alignment::sim3) transform.scale = singular.dot(signs) / estimate_variance;
  transform.translation = ground_truth_centroid - transform.scale * (transform.rotation * estimate_centroid);
  return transform;
}

}  // namespace kazeslam::eval
