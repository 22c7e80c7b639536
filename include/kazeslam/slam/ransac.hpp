// 1-point RANSAC with the two-stage EKF update of Civera et al. (JFR 2010): hypotheses from single matches
// (mean-only EKF updates), support = matches reprojecting within a pixel threshold (low-innovation
// inliers), an adaptive hypothesis count that stops the loop, the update with the best support, the rescue
// of high-innovation inliers by a chi-square test against the updated covariance, and the second update.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/state.hpp"

namespace kazeslam::slam {

struct RansacOptions {
  double confidence = 0.99;                 // p: probability of drawing at least one all-inlier hypothesis
  int max_hypotheses = 1000;                // the count before any support is known
  double inlier_threshold_px = 1.0;         // reprojection distance of a low-innovation inlier
  double rescue_chi2 = kChiSquare95TwoDof;  // gate of the high-innovation rescue
  std::uint64_t seed = 1;                   // of the tracker's generator: runs are reproducible

  void validate() const;  // throws std::invalid_argument naming the option
};

// ceil(log(1 - p) / log(1 - w)) for the inlier ratio w of the best support so far (one match per
// hypothesis, so w^1 is the chance of an all-inlier draw), between 1 and `cap`.
std::size_t hypotheses_needed(double inlier_ratio, double confidence, std::size_t cap);

struct RansacOutcome {
  std::vector<std::size_t> low_innovation_inliers;  // indices into the matches
  std::vector<std::size_t> rescued;                 // high-innovation inliers
  std::size_t hypotheses = 0;                       // hypotheses evaluated
  bool low_update_failed = false;
  bool high_update_failed = false;
  double ransac_ms = 0.0;  // hypotheses and their support
  double low_update_ms = 0.0;
  double rescue_ms = 0.0;  // re-prediction and chi-square test of the rest
  double high_update_ms = 0.0;
};

// Runs the whole procedure on individually compatible matches (predictions from the current state) and
// updates the state. pixel_variance: R = pixel_variance * I.
RansacOutcome one_point_ransac_update(FilterState& state, std::span<const Match> matches, const PinholeCamera& camera,
                                      double pixel_variance, const RansacOptions& options, std::mt19937_64& random);

}  // namespace kazeslam::slam
