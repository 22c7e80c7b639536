#include "kazeslam/eval/alignment.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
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

// The largest coordinate of the points about `centre`: a scale that squares nothing, so that it neither
// overflows nor underflows for any finite positions (1e-200 or 1e200 metres).
double extent(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& centre) {
  double largest = 0.0;
  for (const Eigen::Vector3d& p : points) largest = std::max(largest, (p - centre).cwiseAbs().maxCoeff());
  return largest;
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
  // Umeyama's method on both sets centred and divided by their extents, so that its squares stay far
  // from overflow and underflow; the rotation is the same, the scale is rescaled below. A spread that is
  // rounding noise of the coordinates themselves is no spread.
  const double estimate_extent = extent(estimate, estimate_centroid);
  const double ground_truth_extent = extent(ground_truth, ground_truth_centroid);
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  if (!(estimate_extent > kRankTolerance * extent(estimate, origin)) ||
      !(ground_truth_extent > kRankTolerance * extent(ground_truth, origin))) {
    throw std::invalid_argument("alignment: the estimated or the ground-truth positions are all the same point");
  }

  Eigen::Matrix3d cross_covariance = Eigen::Matrix3d::Zero();  // ground truth x estimate^T
  double estimate_variance = 0.0;
  double ground_truth_variance = 0.0;
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    const Eigen::Vector3d x = (estimate[k] - estimate_centroid) / estimate_extent;
    const Eigen::Vector3d y = (ground_truth[k] - ground_truth_centroid) / ground_truth_extent;
    cross_covariance += y * x.transpose();
    estimate_variance += x.squaredNorm();
    ground_truth_variance += y.squaredNorm();
  }
  cross_covariance /= n;
  estimate_variance /= n;
  ground_truth_variance /= n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross_covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d singular = svd.singularValues();  // descending
  const double magnitude = std::sqrt(estimate_variance * ground_truth_variance);
  if (!(singular(0) > kRankTolerance * magnitude)) {
    throw std::invalid_argument("alignment: the estimated and the ground-truth positions are uncorrelated");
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
  if (kind == Alignment::sim3) {
    transform.scale = singular.dot(signs) / estimate_variance * (ground_truth_extent / estimate_extent);
  }
  transform.translation = ground_truth_centroid - transform.scale * (transform.rotation * estimate_centroid);
  if (!std::isfinite(transform.scale) || !transform.translation.allFinite()) {
    // A scale between the two sets beyond the range of a double (1e-200 against 1e200 metres).
    std::ostringstream message;
    message << "alignment: the scale between the estimated and the ground-truth positions is not representable "
            << "(extents " << estimate_extent << " and " << ground_truth_extent << ")";
    throw std::invalid_argument(message.str());
  }
  return transform;
}

}  // namespace kazeslam::eval
