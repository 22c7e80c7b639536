// Keypoint selection against a plain sequential transcription of AKAZE's order, and in two parts: the
// finer levels while the last octave is still being computed (select_early), then the rest (select),
// which must give exactly what one select() gives, frame after frame.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "kazeslam/scalespace/backend.hpp"
#include "kazeslam/scalespace/detector.hpp"
#include "kazeslam/scalespace/extrema.hpp"
#include "kazeslam/scalespace/plan.hpp"
#include "support/backend_agreement.hpp"
#include "support/test_images.hpp"

namespace kazeslam::scalespace {
namespace {

struct Frame {
  ScaleSpacePlan plan;
  KeypointSelector::Candidates candidates;
};

Frame candidates_of(const cv::Mat& image, const DetectorOptions& options) {
  Frame frame{make_plan(options, image.cols, image.rows), {}};
  cv::Mat1f unit;
  to_unit_float(image, unit);
  const auto backend = make_backend(BackendKind::Cpu);
  StageTimes times;
  backend->compute(frame.plan, unit, times);
  backend->find_candidates(frame.plan, frame.candidates, times);
  return frame;
}

std::vector<DetectorOptions> option_sets() {
  DetectorOptions defaults;
  DetectorOptions no_border;
  no_border.border_margin = 0.0f;
  DetectorOptions one_sublevel;  // the finer levels are a single level
  one_sublevel.octaves = 2;
  one_sublevel.sublevels = 1;
  one_sublevel.border_margin = 0.0f;
  DetectorOptions two_sublevels;
  two_sublevels.octaves = 3;
  two_sublevels.sublevels = 2;
  two_sublevels.threshold = 0.0005f;
  return {defaults, no_border, one_sublevel, two_sublevels};
}

// AKAZE's selection as the reference behaviour describes it, one candidate at a time: within a level in
// raster order, a candidate is compared with the first kept candidate (raster order) in the window
// [x-r, x+r) x [y-r, y+r) within distance r, replaces it when stronger and is dropped otherwise; then
// level by level upwards, each level's kept candidates remove the weaker first kept neighbours they have
// on the level below (radius and coordinates in the finer level's pixels); then level by level
// downwards, on the level above (in the coarser level's).
Keypoints sequential_selection(const ScaleSpacePlan& plan, const KeypointSelector::Candidates& candidates) {
  using Pixel = std::pair<int, int>;  // (y, x): raster order
  const std::size_t n = plan.level_count();
  std::vector<std::set<Pixel>> kept(n);
  std::vector<std::map<Pixel, float>> response(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (const Candidate& c : candidates[i]) response[i][{c.y, c.x}] = c.response;
  }
  const auto first_kept = [&](std::size_t level, int x, int y, int r) -> std::optional<Pixel> {
    for (const Pixel& p : kept[level]) {
      const int dy = p.first - y;
      const int dx = p.second - x;
      if (dy >= -r && dy < r && dx >= -r && dx < r && dx * dx + dy * dy <= r * r) return p;
    }
    return std::nullopt;
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (const Candidate& c : candidates[i]) {
      if (const auto rival = first_kept(i, c.x, c.y, plan.levels[i].derivative_radius)) {
        if (!(c.response > response[i][*rival])) continue;
        kept[i].erase(*rival);
      }
      kept[i].insert({c.y, c.x});
    }
  }
  const auto thin = [&](std::size_t from, std::size_t to) {
    const bool down = to < from;
    const auto ratio = static_cast<int>(std::lround(down ? plan.levels[from].octave_scale / plan.levels[to].octave_scale
                                                         : plan.levels[to].octave_scale / plan.levels[from].octave_scale));
    const int r = down ? plan.levels[from].derivative_radius * ratio : plan.levels[to].derivative_radius;
    const std::set<Pixel> thinning = kept[from];
    for (const Pixel& p : thinning) {
      const float strength = response[from][p];
      const int x = down ? p.second * ratio : p.second / ratio;
      const int y = down ? p.first * ratio : p.first / ratio;
      if (const auto rival = first_kept(to, x, y, r)) {
        if (strength > response[to][*rival]) kept[to].erase(*rival);
      }
    }
  };
  for (std::size_t i = 1; i < n; ++i) thin(i, i - 1);
  for (std::size_t i = n - 1; i-- > 0;) thin(i, i + 1);

  Keypoints keypoints;
  for (std::size_t i = 0; i < n; ++i) {
    const LevelGeometry& g = plan.levels[i];
    for (const Candidate& c : candidates[i]) {
      if (kept[i].count({c.y, c.x}) == 0 || std::fabs(c.dx) > 1.0f || std::fabs(c.dy) > 1.0f) continue;
      Keypoint kp;
      kp.x = (static_cast<float>(c.x) + c.dx) * g.octave_scale + 0.5f * (g.octave_scale - 1.0f);
      kp.y = (static_cast<float>(c.y) + c.dy) * g.octave_scale + 0.5f * (g.octave_scale - 1.0f);
      kp.response = c.response;
      kp.level = static_cast<int>(i);
      keypoints.push_back(kp);
    }
  }
  return keypoints;
}

TEST(KeypointSelection, FollowsAkazesSequentialOrder) {
  for (const DetectorOptions& options : option_sets()) {
    const Frame frame = candidates_of(test::textured_image(640, 480), options);
    KeypointSelector selector;
    const Keypoints keypoints = selector.select(frame.plan, frame.candidates);
    const Keypoints expected = sequential_selection(frame.plan, frame.candidates);
    EXPECT_GT(expected.size(), 10u);
    EXPECT_TRUE(test::identical(keypoints, expected)) << expected.size() << " keypoints expected, got " << keypoints.size();
  }
}

TEST(KeypointSelection, EarlyThenRestEqualsAllAtOnce) {
  for (const DetectorOptions& options : option_sets()) {
    const Frame frame = candidates_of(test::textured_image(640, 480), options);
    ASSERT_GT(KeypointSelector::early_levels(frame.plan), 0u);
    KeypointSelector at_once;
    KeypointSelector in_two;
    const Keypoints expected = at_once.select(frame.plan, frame.candidates);
    in_two.select_early(frame.plan, frame.candidates);
    const Keypoints keypoints = in_two.select(frame.plan, frame.candidates);
    EXPECT_GT(expected.size(), 10u);
    EXPECT_TRUE(test::identical(keypoints, expected)) << expected.size() << " keypoints expected, got " << keypoints.size();
  }
}

TEST(KeypointSelection, OneSelectorOverFramesWithAndWithoutTheEarlyPart) {
  const DetectorOptions options;
  const Frame first = candidates_of(test::textured_image(640, 480, 1), options);
  const Frame second = candidates_of(test::textured_image(640, 480, 2), options);
  const Frame smaller = candidates_of(test::textured_image(320, 240, 3), options);
  KeypointSelector reused;
  for (const Frame* frame : {&first, &second, &smaller, &first}) {
    KeypointSelector fresh;
    const Keypoints expected = fresh.select(frame->plan, frame->candidates);
    EXPECT_TRUE(test::identical(reused.select(frame->plan, frame->candidates), expected));
    reused.select_early(frame->plan, frame->candidates);
    EXPECT_TRUE(test::identical(reused.select(frame->plan, frame->candidates), expected));
  }
}

// A frame whose computation failed after the early part (Detector::detect abandons it) leaves no kept
// candidates behind for the next one. The failed frame's low threshold and zero border keep candidates
// everywhere, where the next frame's would meet them.
TEST(KeypointSelection, AnAbandonedFrameLeavesNoTrace) {
  DetectorOptions options;
  options.border_margin = 0.0f;
  DetectorOptions dense = options;
  dense.threshold = 1e-6f;
  const Frame failed = candidates_of(test::textured_image(640, 480, 1), dense);
  const Frame next = candidates_of(test::textured_image(640, 480, 2), options);
  KeypointSelector fresh;
  const Keypoints expected = fresh.select(next.plan, next.candidates);
  KeypointSelector reused;
  reused.select_early(failed.plan, failed.candidates);
  reused.abandon();
  EXPECT_TRUE(test::identical(reused.select(next.plan, next.candidates), expected));
}

TEST(KeypointSelection, OneOctaveHasNoEarlyLevels) {
  DetectorOptions options;
  options.octaves = 1;
  EXPECT_EQ(KeypointSelector::early_levels(make_plan(options, 640, 480)), 0u);
  EXPECT_EQ(KeypointSelector::early_levels(make_plan({}, 640, 480)), 12u);
}

}  // namespace
}  // namespace kazeslam::scalespace
