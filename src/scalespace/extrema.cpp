#include "kazeslam/scalespace/extrema.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <cstdint>
#include <bit>
#include <optional>
#include <stdexcept>

#include <tbb/parallel_for.h>

namespace kazeslam::scalespace {

namespace {

struct Pixel {
  int x;
  int y;
};

// The first kept pixel in raster order inside the window [x-r, x+r) x [y-r, y+r) that lies within
// distance r of (x, y): AKAZE's neighbour search, whose half-open window the reference behaviour keeps.
std::optional<Pixel> first_kept_neighbour(const OccupancyMask& kept, int x, int y, int r) {
  const int y_end = std::min(y + r, kept.height());
  const int x_begin = std::max(x - r, 0);
  const int x_end = std::min(x + r, kept.width());
  for (int j = std::max(y - r, 0); j < y_end; ++j) {
    for (int i = x_begin; i < x_end; i += 64) {
      for (std::uint64_t bits = kept.bits(i, j, std::min(64, x_end - i)); bits != 0; bits &= bits - 1) {
        const int k = i + std::countr_zero(bits);
        if ((k - x) * (k - x) + (j - y) * (j - y) <= r * r) return Pixel{k, j};
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::size_t KeypointSelector::early_levels(const ScaleSpacePlan& plan) {
  const int last_octave = plan.levels.empty() ? 0 : plan.levels.back().octave;
  std::size_t first_of_last_octave = 0;
  while (first_of_last_octave < plan.level_count() && plan.levels[first_of_last_octave].octave < last_octave) {
    ++first_of_last_octave;
  }
  return first_of_last_octave;
}

void KeypointSelector::prepare(const ScaleSpacePlan& plan) {
  const std::size_t n = plan.level_count();
  kept_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const LevelGeometry& g = plan.levels[i];
    if (kept_[i].height() != g.height || kept_[i].width() != g.width) kept_[i] = OccupancyMask(g.width, g.height);
  }
  row_first_.resize(n);
  was_kept_.resize(n);
  per_level_.resize(n);
}

// A kept pixel is a candidate: its response comes from the candidates of its row, a few entries in cache,
// rather than from the level's response image, a cache miss far from the last one (4000 of them a frame
// at 640x480).
float KeypointSelector::kept_response(const Candidates& candidates, std::size_t level, int x, int y) const {
  const std::vector<Candidate>& row_candidates = candidates[level];
  for (int k = row_first_[level][y]; k < row_first_[level][y + 1]; ++k) {
    if (row_candidates[k].x == x) return row_candidates[k].response;
  }
  throw std::logic_error("a kept pixel that is not a candidate: the candidates are not in raster order");
}

void KeypointSelector::select_levels(const ScaleSpacePlan& plan, const Candidates& candidates, std::size_t begin,
                                     std::size_t end) {
  const auto levels = [](std::size_t from, std::size_t to, const auto& f) {
    if (from < to) tbb::parallel_for(from, to, f);
  };
  const auto clamped = [](std::size_t level, std::size_t back) { return level > back ? level - back : 0; };

  // Same level: a candidate replaces the first kept neighbour it beats, and is dropped otherwise.
  // Levels are independent here.
  levels(begin, end, [&](std::size_t i) {
    std::vector<int>& first = row_first_[i];
    first.assign(static_cast<std::size_t>(plan.levels[i].height) + 1, 0);
    for (const Candidate& c : candidates[i]) ++first[c.y + 1];
    for (std::size_t y = 1; y < first.size(); ++y) first[y] += first[y - 1];
    const int r = plan.levels[i].derivative_radius;
    for (const Candidate& c : candidates[i]) {
      if (const auto rival = first_kept_neighbour(kept_[i], c.x, c.y, r)) {
        if (!(c.response > kept_response(candidates, i, rival->x, rival->y))) continue;
        kept_[i].clear(rival->x, rival->y);
      }
      kept_[i].set(c.x, c.y);
    }
  });
  const auto is_kept = [&](std::size_t level, const Candidate& c) { return kept_[level].test(c.x, c.y); };

  // Then each level removes the weaker neighbours it has on the level below, from the bottom up, and
  // then on the level above, from the top down. In that order, the pass of level i reads its own mask
  // before any other pass changes it, and changes only its neighbour's mask, which no other pass of the
  // same sweep reads. So with each level's kept candidates noted before a sweep, its passes run in
  // parallel and give the sequential result.
  const auto note_kept = [&](std::size_t from, std::size_t to) {
    levels(from, to, [&](std::size_t i) {
      was_kept_[i].resize(candidates[i].size());
      for (std::size_t k = 0; k < candidates[i].size(); ++k) was_kept_[i][k] = is_kept(i, candidates[i][k]);
    });
  };
  // Level `from` removes the weaker kept neighbours it has on the adjacent level `to`, searching the
  // derivative radius of the coarser of the two.
  const auto thin = [&](std::size_t from, std::size_t to) {
    const bool down = to < from;
    const int ratio = static_cast<int>(down ? plan.levels[from].octave_scale / plan.levels[to].octave_scale
                                            : plan.levels[to].octave_scale / plan.levels[from].octave_scale);
    const int r = down ? plan.levels[from].derivative_radius * ratio : plan.levels[to].derivative_radius;
    for (std::size_t k = 0; k < candidates[from].size(); ++k) {
      if (!was_kept_[from][k]) continue;
      const Candidate& c = candidates[from][k];
      const int x = down ? c.x * ratio : c.x / ratio;
      const int y = down ? c.y * ratio : c.y / ratio;
      if (const auto rival = first_kept_neighbour(kept_[to], x, y, r)) {
        if (c.response > kept_response(candidates, to, rival->x, rival->y)) kept_[to].clear(rival->x, rival->y);
      }
    }
  };
  // With the levels before `begin` taken as far as they could be without these: level i's downward pass
  // needs levels i-1 and i, its upward pass the downward passes of levels i+1 and i+2, and its keypoints
  // the passes of both of its neighbours.
  const std::size_t n = plan.level_count();
  const std::size_t up_end = end == n ? n : clamped(end, 1);
  note_kept(begin, end);
  levels(std::max<std::size_t>(begin, 1), end, [&](std::size_t i) { thin(i, i - 1); });
  note_kept(clamped(begin, 1), up_end);
  levels(clamped(begin, 2), end == n ? n - 1 : clamped(end, 2), [&](std::size_t i) { thin(i, i + 1); });

  // Sub-pixel refinement, level by level in parallel.
  levels(clamped(begin, 1), up_end, [&](std::size_t i) {
    Keypoints& keypoints = per_level_[i];
    keypoints.clear();
    const LevelGeometry& g = plan.levels[i];
    for (const Candidate& c : candidates[i]) {
      if (!is_kept(i, c)) continue;
      // The backend fitted the offset when it found the candidate (stages::subpixel_offset).
      const float dx = plan.options.subpixel ? c.dx : 0.0f;
      const float dy = plan.options.subpixel ? c.dy : 0.0f;
      if (std::fabs(dx) > 1.0f || std::fabs(dy) > 1.0f) continue;  // not a stable extremum
      const float s = g.octave_scale;
      Keypoint kp;
      kp.x = (static_cast<float>(c.x) + dx) * s + 0.5f * (s - 1.0f);
      kp.y = (static_cast<float>(c.y) + dy) * s + 0.5f * (s - 1.0f);
      kp.size = 2.0f * g.sigma * plan.options.derivative_factor;
      kp.response = c.response;
      kp.octave = g.octave;
      kp.level = static_cast<int>(i);
      keypoints.push_back(kp);
    }
    for (const Candidate& c : candidates[i]) kept_[i].clear(c.x, c.y);
  });
}

void KeypointSelector::select_early(const ScaleSpacePlan& plan, const Candidates& candidates) {
  prepare(plan);
  early_done_ = early_levels(plan);
  select_levels(plan, candidates, 0, early_done_);
}

Keypoints KeypointSelector::select(const ScaleSpacePlan& plan, const Candidates& candidates) {
  prepare(plan);
  try {
    select_levels(plan, candidates, early_done_, plan.level_count());
  } catch (...) {
    abandon();
    throw;
  }
  early_done_ = 0;
  Keypoints keypoints;
  for (const Keypoints& level : per_level_) keypoints.insert(keypoints.end(), level.begin(), level.end());
  return keypoints;
}

void KeypointSelector::abandon() {
  for (OccupancyMask& mask : kept_) mask = OccupancyMask(mask.width(), mask.height());
  early_done_ = 0;
}

void keep_strongest(Keypoints& keypoints, std::size_t count) {
  if (count == 0 || keypoints.size() <= count) return;
  std::vector<std::size_t> order(keypoints.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return keypoints[a].response > keypoints[b].response; });
  order.resize(count);
  std::sort(order.begin(), order.end());
  Keypoints strongest;
  strongest.reserve(count);
  for (std::size_t i : order) strongest.push_back(keypoints[i]);
  keypoints = std::move(strongest);
}

}  // namespace kazeslam::scalespace
