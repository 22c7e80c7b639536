// Map management rules: deletion by measured/predicted ratio and by age, eviction of out-of-view features,
// and the choice of new features (strongest first, free cells, border).
#include <gtest/gtest.h>

#include "kazeslam/slam/map_management.hpp"

namespace kazeslam::slam {
namespace {

FilterState state_with_counts(const std::vector<FeatureCounts>& counts) {
  FilterState state;
  for (const FeatureCounts& c : counts) {
    const FeatureId id = state.add_feature(FeatureKind::Xyz, Eigen::Vector3d(0, 0, 1), Eigen::MatrixXd::Zero(3, state.dimension()),
                                           Eigen::MatrixXd::Identity(3, 3), c.created_cycle);
    state.find(id)->counts = c;
  }
  return state;
}

TEST(MapManagement, DeletesRarelyMeasuredFeaturesOncePredictedMoreThanFiveTimes) {
  const FilterState state = state_with_counts({
      {6, 2, 0, 0, true},   // 2 < 3: deleted
      {5, 0, 0, 0, true},   // predicted only 5 times: kept
      {6, 3, 0, 0, true},   // exactly half: kept
      {40, 19, 0, 0, true}  // 19 < 20: deleted
  });
  EXPECT_EQ(features_to_delete(state, MapOptions{}, 100), (std::vector<FeatureId>{1, 4}));
}

TEST(MapManagement, AgePruningIsOffByDefaultAndDeletesOldFeaturesWhenSet) {
  const FilterState state = state_with_counts({{1, 1, 10, 10, true}, {1, 1, 13, 13, true}});
  EXPECT_TRUE(features_to_delete(state, MapOptions{}, 14).empty());
  MapOptions paper;
  paper.max_feature_age = 3;
  EXPECT_EQ(features_to_delete(state, paper, 14), std::vector<FeatureId>{1});  // 4 cycles old
}

TEST(MapManagement, EvictsOnlyOutOfViewFeaturesLeastRecentlyMeasuredFirst) {
  const FilterState state = state_with_counts({
      {9, 9, 0, 50, false}, {9, 9, 0, 20, false}, {9, 9, 0, 10, true}, {9, 9, 0, 30, false}});
  MapOptions options;
  options.max_features = 5;
  EXPECT_TRUE(features_to_evict(state, options, 1).empty());
  EXPECT_EQ(features_to_evict(state, options, 3), (std::vector<FeatureId>{2, 4}));
  // Never the visible one, even when more room is wanted than out-of-view features exist.
  EXPECT_EQ(features_to_evict(state, options, 10), (std::vector<FeatureId>{2, 4, 1}));
}

TEST(MapManagement, ChoosesTheStrongestDetectionsInFreeCellsAwayFromTheBorder) {
  MapOptions options;
  options.grid_columns = 4;  // 160 x 160 px cells on 640 x 480
  options.grid_rows = 3;
  const std::vector<cv::KeyPoint> detections = {
      {{100, 100}, 7, -1, 0.5f},  // 0: cell (0, 0)
      {{120, 110}, 7, -1, 0.9f},  // 1: cell (0, 0), stronger
      {{300, 100}, 7, -1, 0.8f},  // 2: cell (1, 0), occupied by a prediction
      {{500, 300}, 7, -1, 0.7f},  // 3: cell (3, 1)
      {{630, 300}, 7, -1, 1.0f},  // 4: strongest, but 9 px from the border
      {{200, 400}, 7, -1, 0.1f},  // 5: cell (1, 2)
  };
  const std::vector<Eigen::Vector2d> predicted = {{250, 60}};
  EXPECT_EQ(choose_new_features(detections, predicted, 640, 480, 10, options), (std::vector<std::size_t>{1, 3, 5}));
  EXPECT_EQ(choose_new_features(detections, predicted, 640, 480, 2, options), (std::vector<std::size_t>{1, 3}));
  EXPECT_TRUE(choose_new_features(detections, predicted, 640, 480, 0, options).empty());
}

}  // namespace
}  // namespace kazeslam::slam
