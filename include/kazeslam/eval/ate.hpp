// Trajectory accuracy as in the TUM RGB-D benchmark (Sturm et al., IROS 2012): the absolute trajectory
// error (ATE) of aligned positions, as evaluate_ate.py and evo_ape compute it, and the relative pose error
// (RPE) per second of motion, as evaluate_rpe.py --fixed_delta --delta 1 --delta_unit s does.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "kazeslam/eval/alignment.hpp"
#include "kazeslam/eval/association.hpp"
#include "kazeslam/eval/trajectory.hpp"

namespace kazeslam::eval {

// Summary of a list of errors, as the TUM scripts print it (std is numpy's population deviation).
struct ErrorStatistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};

// Throws std::invalid_argument for an empty list.
ErrorStatistics summarise_errors(std::vector<double> errors);

// Position errors in metres after an alignment.
struct AteStatistics : ErrorStatistics {
  std::size_t pairs = 0;
  double scale = 1.0;  // of the alignment; 1 for SE(3)
};

struct AteResult {
  SimilarityTransform alignment;
  AteStatistics statistics;
  std::vector<double> errors;  // |ground_truth[k] - alignment(estimate[k])|, per pair
};

// The distances |ground_truth[k] - alignment(estimate[k])|; the spans must have the same size.
std::vector<double> position_errors(std::span<const Eigen::Vector3d> estimate,
                                    std::span<const Eigen::Vector3d> ground_truth,
                                    const SimilarityTransform& alignment);

// Aligns (see align(), whose exceptions it passes on) and measures the remaining position errors.
AteResult absolute_trajectory_error(std::span<const Eigen::Vector3d> estimate,
                                    std::span<const Eigen::Vector3d> ground_truth, Alignment kind);

struct RpeOptions {
  double delta = 1.0;           // seconds between the two poses of a compared pair
  double estimate_scale = 1.0;  // applied to the estimate's relative translations (a Sim(3) scale)
};

struct RpeStatistics {
  std::size_t pairs = 0;
  ErrorStatistics translation;   // metres
  ErrorStatistics rotation_deg;  // degrees
};

// Relative pose errors of associated poses (ground_truth[k] and estimate[k] belong together, in time
// order): for each k, the pose l whose estimate stamp is closest to stamp_k + delta gives
// E = (P_k^-1 P_l) (Q_k^-1 Q_l)^-1 with Q the ground truth and P the estimate, the order evaluate_rpe.py
// uses (its ominus of the backward motions). As in evaluate_rpe.py a
// pair whose l is the last pose is left out (it stands for every stamp past the end); so is one with
// l == k (a gap of more than 2 delta). Nothing when no pair remains. Throws std::invalid_argument when
// the spans differ in size or delta is not positive.
std::optional<RpeStatistics> relative_pose_error(std::span<const StampedPose> ground_truth,
                                                 std::span<const StampedPose> estimate, const RpeOptions& options);

struct EvaluationOptions {
  AssociationOptions association;
  double rpe_delta = 1.0;             // seconds
  bool rpe_with_sim3_scale = false;   // scale the estimate's motion by the Sim(3) scale (monocular runs)
};

struct Evaluation {
  std::vector<StampPair> pairs;  // indices into (ground truth, estimate)
  AteResult se3;
  AteResult sim3;
  std::optional<RpeStatistics> rpe;
};

// Associates the stamps, then computes the SE(3) and Sim(3) ATE and the RPE. Throws std::invalid_argument
// when a trajectory is empty or no stamps associate, and passes on align()'s exceptions (fewer than 3
// pairs, degenerate positions).
Evaluation evaluate(const Trajectory& ground_truth, const Trajectory& estimate, const EvaluationOptions& options = {});

}  // namespace kazeslam::eval
