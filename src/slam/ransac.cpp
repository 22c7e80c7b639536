// 1-point RANSAC and the low/high-innovation updates.
#include "kazeslam/slam/ransac.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "elapsed.hpp"

namespace kazeslam::slam {

void RansacOptions::validate() const {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("RANSAC confidence must lie in (0, 1)");
  if (max_hypotheses < 1) throw std::invalid_argument("RANSAC max_hypotheses must be at least 1");
  if (!(inlier_threshold_px > 0.0 && std::isfinite(inlier_threshold_px))) {
    throw std::invalid_argument("RANSAC inlier_threshold_px must be finite and positive");
  }
  if (!(rescue_chi2 > 0.0 && std::isfinite(rescue_chi2))) throw std::invalid_argument("RANSAC rescue_chi2 must be finite and positive");
}

std::size_t hypotheses_needed(double inlier_ratio, double confidence, std::size_t cap) {
  if (inlier_ratio >= 1.0) return 1;
  if (inlier_ratio <= 0.0) return cap;
  const double needed = std::ceil(std::log(1.0 - confidence) / std::log(1.0 - inlier_ratio));
  return std::clamp(static_cast<std::size_t>(std::max(needed, 1.0)), std::size_t{1}, cap);
}

namespace {

std::vector<Match> subset(std::span<const Match> matches, std::span<const std::size_t> indices) {
  std::vector<Match> out;
  out.reserve(indices.size());
  for (const std::size_t i : indices) out.push_back(matches[i]);
  return out;
}

// The best support over adaptively many hypotheses.
std::vector<std::size_t> low_innovation_inliers(const FilterState& state, std::span<const Match> matches,
                                                std::span<const FeatureSlot> slots, const PinholeCamera& camera,
                                                double pixel_variance, const RansacOptions& options,
                                                std::mt19937_64& random, std::size_t& hypotheses) {
  const double threshold_sq = options.inlier_threshold_px * options.inlier_threshold_px;
  std::uniform_int_distribution<std::size_t> pick(0, matches.size() - 1);
  std::size_t needed = static_cast<std::size_t>(options.max_hypotheses);
  std::vector<std::size_t> best, support;
  Eigen::VectorXd hypothesis;
  for (hypotheses = 0; hypotheses < needed; ++hypotheses) {
    const std::size_t drawn = pick(random);
    if (!ekf_mean_update(state, matches.subspan(drawn, 1), pixel_variance, hypothesis)) continue;
    support.clear();
    for (std::size_t k = 0; k < matches.size(); ++k) {
      const std::optional<Eigen::Vector2d> pixel = predict_pixel(hypothesis, slots[k], camera);
      if (pixel && (*pixel - matches[k].measured).squaredNorm() < threshold_sq) support.push_back(k);
    }
    if (support.size() > best.size()) {
      best.swap(support);
      const double inlier_ratio = static_cast<double>(best.size()) / static_cast<double>(matches.size());
      needed = std::min(needed, hypotheses_needed(inlier_ratio, options.confidence, needed));
    }
  }
  return best;
}

}  // namespace

RansacOutcome one_point_ransac_update(FilterState& state, std::span<const Match> matches, const PinholeCamera& camera,
                                      double pixel_variance, const RansacOptions& options, std::mt19937_64& random) {
  RansacOutcome out;
  if (matches.empty()) return out;
  std::vector<FeatureSlot> slots;
  slots.reserve(matches.size());
  for (const Match& match : matches) {
    const FeatureSlot* slot = state.find(match.prediction.id);
    if (!slot) throw std::invalid_argument("one_point_ransac_update: a match names a feature the state does not hold");
    slots.push_back(*slot);
  }

  const Elapsed ransac_time;
  out.low_innovation_inliers =
      low_innovation_inliers(state, matches, slots, camera, pixel_variance, options, random, out.hypotheses);
  out.ransac_ms = ransac_time.ms();

  const Elapsed low_time;
  out.low_update_failed = !ekf_update(state, subset(matches, out.low_innovation_inliers), pixel_variance);
  out.low_update_ms = low_time.ms();

  // Re-predict the other matches from the updated state; the update moved no feature in the state's layout.
  const Elapsed rescue_time;
  std::vector<bool> is_low(matches.size(), false);
  for (const std::size_t i : out.low_innovation_inliers) is_low[i] = true;
  std::vector<Match> rescued_matches;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    if (is_low[k]) continue;
    const std::optional<MeasurementPrediction> prediction = predict_measurement(state, slots[k], camera, pixel_variance);
    if (!prediction) continue;
    const Match rescued{*prediction, matches[k].measured};
    if (squared_mahalanobis(prediction->innovation_covariance, rescued.innovation()) < options.rescue_chi2) {
      out.rescued.push_back(k);
      rescued_matches.push_back(rescued);
    }
  }
  out.rescue_ms = rescue_time.ms();

  const Elapsed high_time;
  out.high_update_failed = !ekf_update(state, rescued_matches, pixel_variance);
  out.high_update_ms = high_time.ms();
  return out;
}

}  // namespace kazeslam::slam
