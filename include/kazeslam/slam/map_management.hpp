// Map management (Civera et al. 2010): which features to delete (rarely measured where predicted, or older
// than the paper's pruning age), which inverse-depth features to convert to points (linearity index), which
// out-of-view features to evict when the state is full, and which detections to initialise (strongest
// first, in grid cells free of predicted features) to keep a target number of measured features.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "kazeslam/slam/state.hpp"

namespace kazeslam::slam {

struct MapOptions {
  // New features are initialised while fewer than this many were measured in the last frame (reference: ~25).
  int target_measured_features = 25;
  // Keypoints are detected on a frame only when the frame before it measured fewer than
  // target_measured_features + detection_margin features, so that detection can run beside the filter
  // (the frame's own count is known only once it is tracked). Detections are used at the next frame when
  // it still needs features; a frame that turns out to need them without having been detected takes them
  // one frame later. A large margin detects every frame; 0 costs no measurable accuracy (docs/slam.md).
  int detection_margin = 0;
  // A frame that initialises features adds enough of them to bring the last frame's measured count to
  // target_measured_features + initialisation_surplus. 0 is the reference's rule (add what is missing):
  // with an expensive detector it detects again whenever one feature is lost; a surplus lets one
  // detection serve several frames, at the cost of a larger state (docs/slam.md measures the trade).
  int initialisation_surplus = 0;
  // The image is divided into grid_columns x grid_rows cells; a new feature needs a cell that holds no
  // predicted feature, and each cell receives at most one per frame.
  int grid_columns = 8;
  int grid_rows = 6;
  // px: new features keep their stored 41x41 patch inside the image.
  double border_margin_px = 21.0;
  // Deletion: once predicted more than this many times, a feature measured in fewer than
  // min_measured_ratio of those frames is deleted.
  int min_predictions_before_deletion = 5;
  double min_measured_ratio = 0.5;
  // Inverse-depth features with a linearity index below this become points.
  double linearity_threshold = 0.1;
  // The paper's aggressive pruning: delete features more than this many EKF cycles old (the paper says 3).
  // 0 disables it, the default: the paper gives no measurement for its value, so a default has to come
  // from measuring ATE with and without it on the target sequences (docs/slam.md).
  int max_feature_age = 0;
  // Upper bound on features in the state, so that memory and the O(n^2) cost per frame stay bounded on
  // long runs; when full, features not predicted in the last frame are evicted, least recently measured first.
  int max_features = 100;

  void validate() const;  // throws std::invalid_argument naming the option
};

// Features that map management deletes at `cycle` (the EKF cycle now beginning).
std::vector<FeatureId> features_to_delete(const FilterState& state, const MapOptions& options, std::uint64_t cycle);

// Inverse-depth features whose linearity index is below the threshold.
std::vector<FeatureId> features_to_convert(const FilterState& state, const MapOptions& options);

// Features to evict so that `incoming` new ones fit under max_features: only features that were not
// predicted in the last frame, least recently measured first (older ids first on ties); may return fewer.
std::vector<FeatureId> features_to_evict(const FilterState& state, const MapOptions& options, std::size_t incoming);

// Indices into `detections` of at most `count` keypoints to initialise, strongest response first: each lies
// at least border_margin_px inside the width x height image, in a grid cell with no `predicted_pixels`
// and no other chosen keypoint.
std::vector<std::size_t> choose_new_features(std::span<const cv::KeyPoint> detections,
                                             std::span<const Eigen::Vector2d> predicted_pixels, int width, int height,
                                             std::size_t count, const MapOptions& options);

}  // namespace kazeslam::slam
