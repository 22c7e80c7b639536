// Deletion, conversion, eviction and new-feature selection of map management.
#include "kazeslam/slam/map_management.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "kazeslam/slam/feature_init.hpp"

namespace kazeslam::slam {

void MapOptions::validate() const {
  if (target_measured_features < 0) throw std::invalid_argument("map target_measured_features must not be negative");
  if (detection_margin < 0) throw std::invalid_argument("map detection_margin must not be negative");
  if (initialisation_surplus < 0) throw std::invalid_argument("map initialisation_surplus must not be negative");
  if (grid_columns < 1 || grid_rows < 1) throw std::invalid_argument("map grid_columns and grid_rows must be at least 1");
  if (!(border_margin_px >= 0.0 && std::isfinite(border_margin_px))) {
    throw std::invalid_argument("map border_margin_px must be finite and non-negative");
  }
  if (min_predictions_before_deletion < 0) throw std::invalid_argument("map min_predictions_before_deletion must not be negative");
  if (!(min_measured_ratio >= 0.0 && min_measured_ratio <= 1.0)) {
    throw std::invalid_argument("map min_measured_ratio must lie in [0, 1]");
  }
  if (!(linearity_threshold >= 0.0)) throw std::invalid_argument("map linearity_threshold must not be negative");
  if (max_feature_age < 0) throw std::invalid_argument("map max_feature_age must not be negative (0 disables it)");
  if (max_features < 1) throw std::invalid_argument("map max_features must be at least 1");
}

std::vector<FeatureId> features_to_delete(const FilterState& state, const MapOptions& options, std::uint64_t cycle) {
  std::vector<FeatureId> doomed;
  for (const FeatureSlot& slot : state.features()) {
    const FeatureCounts& c = slot.counts;
    const bool rarely_measured = c.predicted > options.min_predictions_before_deletion &&
                                 c.measured < options.min_measured_ratio * c.predicted;
    const bool too_old = options.max_feature_age > 0 &&
                         cycle - c.created_cycle > static_cast<std::uint64_t>(options.max_feature_age);
    if (rarely_measured || too_old) doomed.push_back(slot.id);
  }
  return doomed;
}

std::vector<FeatureId> features_to_convert(const FilterState& state, const MapOptions& options) {
  std::vector<FeatureId> linear;
  for (const FeatureSlot& slot : state.features()) {
    if (slot.kind == FeatureKind::InverseDepth && linearity_index(state, slot) < options.linearity_threshold) {
      linear.push_back(slot.id);
    }
  }
  return linear;
}

std::vector<FeatureId> features_to_evict(const FilterState& state, const MapOptions& options, std::size_t incoming) {
  const std::size_t capacity = static_cast<std::size_t>(options.max_features);
  const std::size_t total = state.feature_count() + incoming;
  if (total <= capacity) return {};
  std::vector<const FeatureSlot*> out_of_view;
  for (const FeatureSlot& slot : state.features()) {
    if (!slot.counts.predicted_in_last_frame) out_of_view.push_back(&slot);
  }
  std::stable_sort(out_of_view.begin(), out_of_view.end(), [](const FeatureSlot* a, const FeatureSlot* b) {
    return a->counts.last_measured_cycle < b->counts.last_measured_cycle;
  });
  out_of_view.resize(std::min(out_of_view.size(), total - capacity));
  std::vector<FeatureId> evicted;
  for (const FeatureSlot* slot : out_of_view) evicted.push_back(slot->id);
  return evicted;
}

std::vector<std::size_t> choose_new_features(std::span<const cv::KeyPoint> detections,
                                             std::span<const Eigen::Vector2d> predicted_pixels, int width, int height,
                                             std::size_t count, const MapOptions& options) {
  const int columns = options.grid_columns;
  const int rows = options.grid_rows;
  // The cell of a pixel, or -1 outside the image.
  const auto cell_of = [&](double x, double y) {
    if (!(x >= 0.0 && y >= 0.0 && x < width && y < height)) return -1;
    const int column = std::min(static_cast<int>(x * columns / width), columns - 1);
    const int row = std::min(static_cast<int>(y * rows / height), rows - 1);
    return row * columns + column;
  };
  std::vector<bool> occupied(static_cast<std::size_t>(columns * rows), false);
  for (const Eigen::Vector2d& pixel : predicted_pixels) {
    const int cell = cell_of(pixel.x(), pixel.y());
    if (cell >= 0) occupied[static_cast<std::size_t>(cell)] = true;
  }

  std::vector<std::size_t> order(detections.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return detections[a].response > detections[b].response; });
  const double margin = options.border_margin_px;
  std::vector<std::size_t> chosen;
  for (const std::size_t index : order) {
    if (chosen.size() >= count) break;
    const cv::Point2f& pt = detections[index].pt;
    if (!(pt.x >= margin && pt.y >= margin && pt.x <= width - 1 - margin && pt.y <= height - 1 - margin)) continue;
    const int cell = cell_of(pt.x, pt.y);
    if (cell < 0 || occupied[static_cast<std::size_t>(cell)]) continue;
    occupied[static_cast<std::size_t>(cell)] = true;
    chosen.push_back(index);
  }
  return chosen;
}

}  // namespace kazeslam::slam
