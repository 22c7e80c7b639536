// Keypoint selection shared by all backends: suppression of weaker candidates within the keypoint radius
// on the same and the neighbouring levels, sub-pixel refinement, and the final strongest-N cut.
#pragma once

#include <cstdint>
#include <vector>

#include "kazeslam/scalespace/backend.hpp"
#include "kazeslam/scalespace/keypoint.hpp"
#include "kazeslam/scalespace/plan.hpp"

namespace kazeslam::scalespace {

// Follows AKAZE's reference order exactly (reference.md section 1, step 8): within a level, candidates
// are visited in raster order and compared with the first kept candidate inside the radius-s window;
// then each level prunes the level below, and finally each level prunes the level above.
// One bit per pixel of a level: set where a candidate is kept. A level-0 mask at 640x480 is 38 KB, so the
// masks of all levels stay in cache while the neighbour searches hop between them. Rows carry one spare
// word so that a window can be read as two words anywhere in a row.
class OccupancyMask {
 public:
  OccupancyMask() = default;
  OccupancyMask(int width, int height)
      : width_(width), height_(height), words_per_row_(width / 64 + 2),
        words_(static_cast<std::size_t>(words_per_row_) * height, 0) {}

  int width() const { return width_; }
  int height() const { return height_; }
  bool test(int x, int y) const { return (row(y)[x / 64] >> (x % 64)) & 1; }
  void set(int x, int y) { mutable_row(y)[x / 64] |= std::uint64_t{1} << (x % 64); }
  void clear(int x, int y) { mutable_row(y)[x / 64] &= ~(std::uint64_t{1} << (x % 64)); }
  // The bits of pixels [x, x + count) of row y, count <= 64, pixel x in bit 0.
  std::uint64_t bits(int x, int y, int count) const {
    const std::uint64_t* r = row(y) + x / 64;
    const int shift = x % 64;
    std::uint64_t value = r[0] >> shift;
    if (shift != 0) value |= r[1] << (64 - shift);
    return count == 64 ? value : value & ((std::uint64_t{1} << count) - 1);
  }

 private:
  const std::uint64_t* row(int y) const { return words_.data() + static_cast<std::size_t>(y) * words_per_row_; }
  std::uint64_t* mutable_row(int y) { return words_.data() + static_cast<std::size_t>(y) * words_per_row_; }

  int width_ = 0;
  int height_ = 0;
  int words_per_row_ = 0;
  std::vector<std::uint64_t> words_;
};

// The selector keeps one occupancy mask per level across frames; only the touched pixels are reset.
// Levels are processed in parallel (see select()), with the result of the reference's sequential order
// whatever the thread count.
class KeypointSelector {
 public:
  using Candidates = std::vector<std::vector<Candidate>>;

  // The finer levels, those before the last octave, whose selection can start before the last octave
  // is computed: select_early() takes them as far as they go without it.
  static std::size_t early_levels(const ScaleSpacePlan& plan);
  // candidates[i] for i < early_levels(plan): level i's candidates in raster order (the others are not
  // read). Optional; select() does what it has not done.
  void select_early(const ScaleSpacePlan& plan, const Candidates& candidates);
  // candidates[i]: level i's candidates in raster order, the same as select_early's for its levels.
  Keypoints select(const ScaleSpacePlan& plan, const Candidates& candidates);
  // Forgets a frame left unfinished (select_early() without select(), or an exception in select()), whose
  // kept candidates would otherwise stay in the masks.
  void abandon();

 private:
  void prepare(const ScaleSpacePlan& plan);
  // Selects in levels [begin, end), levels before `begin` having been taken as far as they could be.
  void select_levels(const ScaleSpacePlan& plan, const Candidates& candidates, std::size_t begin, std::size_t end);
  float kept_response(const Candidates& candidates, std::size_t level, int x, int y) const;

  std::vector<OccupancyMask> kept_;
  std::vector<std::vector<std::uint8_t>> was_kept_;  // per level, per candidate
  std::vector<std::vector<int>> row_first_;          // per level: index of each row's first candidate
  std::vector<Keypoints> per_level_;
  std::size_t early_done_ = 0;  // levels select_early() took this frame
};

// Keeps the `count` strongest keypoints (by response, ties in detection order), in detection order.
void keep_strongest(Keypoints& keypoints, std::size_t count);

}  // namespace kazeslam::scalespace
