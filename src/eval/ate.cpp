#include "kazeslam/eval/ate.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace kazeslam::eval {

namespace {

// Angle of a rotation; atan2 keeps small angles accurate where acos((trace - 1) / 2) loses them.
double rotation_angle(const Eigen::Quaterniond& q) { return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())); }

// Index of the stamp closest to `target` (the earlier one on a tie); `stamps` sorted and not empty.
std::size_t closest_index(const std::vector<double>& stamps, double target) {
  const auto after = std::lower_bound(stamps.begin(), stamps.end(), target);
  if (after == stamps.begin()) return 0;
  if (after == stamps.end()) return stamps.size() - 1;
  const auto before = after - 1;
  return static_cast<std::size_t>((target - *before <= *after - target ? before : after) - stamps.begin());
}

std::string describe_stamps(const Trajectory& trajectory) {
  std::ostringstream out;
  out << trajectory.size() << " poses, stamps " << std::fixed << std::setprecision(6) << trajectory.front().stamp
      << " to " << trajectory.back().stamp;
  return out.str();
}

}  // namespace

ErrorStatistics summarise_errors(std::vector<double> errors) {
  if (errors.empty()) throw std::invalid_argument("error statistics of an empty list");
  const double n = static_cast<double>(errors.size());
  ErrorStatistics s;
  double sum = 0.0;
  double sum_of_squares = 0.0;
  for (double e : errors) {
    sum += e;
    sum_of_squares += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_of_squares / n);
  double squared_deviations = 0.0;
  for (double e : errors) squared_deviations += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(squared_deviations / n);
  std::sort(errors.begin(), errors.end());
  const std::size_t half = errors.size() / 2;
  s.median = errors.size() % 2 ? errors[half] : 0.5 * (errors[half - 1] + errors[half]);
  s.min = errors.front();
  s.max = errors.back();
  return s;
}

std::vector<double> position_errors(std::span<const Eigen::Vector3d> estimate,
                                    std::span<const Eigen::Vector3d> ground_truth,
                                    const SimilarityTransform& alignment) {
  if (estimate.size() != ground_truth.size()) {
    throw std::invalid_argument("position errors: " + std::to_string(estimate.size()) + " estimated but " +
                                std::to_string(ground_truth.size()) + " ground-truth positions");
  }
  std::vector<double> errors;
  errors.reserve(estimate.size());
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    errors.push_back((ground_truth[k] - alignment.apply(estimate[k])).norm());
  }
  return errors;
}

AteResult absolute_trajectory_error(std::span<const Eigen::Vector3d> estimate,
                                    std::span<const Eigen::Vector3d> ground_truth, Alignment kind) {
  AteResult result;
  result.alignment = align(estimate, ground_truth, kind);
  result.errors = position_errors(estimate, ground_truth, result.alignment);
  result.statistics = {summarise_errors(result.errors), result.errors.size(), result.alignment.scale};
  return result;
}

std::optional<RpeStatistics> relative_pose_error(std::span<const StampedPose> ground_truth,
                                                 std::span<const StampedPose> estimate, const RpeOptions& options) {
  if (ground_truth.size() != estimate.size()) {
    throw std::invalid_argument("relative pose error: " + std::to_string(ground_truth.size()) +
                                " ground-truth poses but " + std::to_string(estimate.size()) + " estimated poses");
  }
  if (!(options.delta > 0.0)) throw std::invalid_argument("relative pose error: delta must be positive");
  std::vector<double> estimate_stamps;
  estimate_stamps.reserve(estimate.size());
  for (const StampedPose& pose : estimate) estimate_stamps.push_back(pose.stamp);

  std::vector<double> translation_errors;
  std::vector<double> rotation_errors_deg;
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    const std::size_t l = closest_index(estimate_stamps, estimate_stamps[k] + options.delta);
    if (l == estimate.size() - 1 || l == k) continue;
    const StampedPose& q_k = ground_truth[k];
    const StampedPose& q_l = ground_truth[l];
    const StampedPose& p_k = estimate[k];
    const StampedPose& p_l = estimate[l];
    // With A = Q_k^-1 Q_l and B = P_k^-1 P_l, evaluate_rpe.py's error is E = B A^-1: rotation R_B R_A^T
    // and translation t_B - R_B R_A^T t_A (the order matters for the translation when R_A != R_B).
    const Eigen::Vector3d true_motion = q_k.orientation.conjugate() * (q_l.position - q_k.position);
    const Eigen::Vector3d estimated_motion =
        options.estimate_scale * (p_k.orientation.conjugate() * (p_l.position - p_k.position));
    const Eigen::Quaterniond true_turn = q_k.orientation.conjugate() * q_l.orientation;
    const Eigen::Quaterniond estimated_turn = p_k.orientation.conjugate() * p_l.orientation;
    const Eigen::Quaterniond error_turn = estimated_turn * true_turn.conjugate();
    translation_errors.push_back((estimated_motion - error_turn * true_motion).norm());
    rotation_errors_deg.push_back(rotation_angle(error_turn) * 180.0 / std::numbers::pi);
  }
  if (translation_errors.empty()) return std::nullopt;
  RpeStatistics statistics;
  statistics.pairs = translation_errors.size();
  statistics.translation = summarise_errors(std::move(translation_errors));
  statistics.rotation_deg = summarise_errors(std::move(rotation_errors_deg));
  return statistics;
}

Evaluation evaluate(const Trajectory& ground_truth, const Trajectory& estimate, const EvaluationOptions& options) {
  if (ground_truth.empty()) throw std::invalid_argument("the ground-truth trajectory has no poses");
  if (estimate.empty()) throw std::invalid_argument("the estimated trajectory has no poses");
  Evaluation evaluation;
  evaluation.pairs = associate(stamps_of(ground_truth), stamps_of(estimate), options.association);
  if (evaluation.pairs.empty()) {
    std::ostringstream message;
    message << "no associated poses within " << options.association.max_difference << " s (offset "
            << options.association.offset << " s): ground truth has " << describe_stamps(ground_truth)
            << ", estimate has " << describe_stamps(estimate);
    throw std::invalid_argument(message.str());
  }

  std::vector<StampedPose> ground_truth_poses;
  std::vector<StampedPose> estimate_poses;
  std::vector<Eigen::Vector3d> ground_truth_positions;
  std::vector<Eigen::Vector3d> estimate_positions;
  for (const StampPair& pair : evaluation.pairs) {
    ground_truth_poses.push_back(ground_truth[pair.first]);
    estimate_poses.push_back(estimate[pair.second]);
    ground_truth_positions.push_back(ground_truth[pair.first].position);
    estimate_positions.push_back(estimate[pair.second].position);
  }
  evaluation.se3 = absolute_trajectory_error(estimate_positions, ground_truth_positions, Alignment::se3);
  evaluation.sim3 = absolute_trajectory_error(estimate_positions, ground_truth_positions, Alignment::sim3);
  RpeOptions rpe_options;
  rpe_options.delta = options.rpe_delta;
  if (options.rpe_with_sim3_scale) rpe_options.estimate_scale = evaluation.sim3.alignment.scale;
  evaluation.rpe = relative_pose_error(ground_truth_poses, estimate_poses, rpe_options);
  return evaluation;
}

}  // namespace kazeslam::eval
