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
// One byte per pixel of a level: 1 where a candidate is kept. Rows carry 8 bytes of padding so that
// the neighbour search can test eight pixels at once anywhere in a row.
struct OccupancyMask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bytes;

  OccupancyMask() = default;
  OccupancyMask(int w, int h) : width(w), height(h), bytes(static_cast<std::size_t>(w + 8) * h, 0) {}
  const std::uint8_t* row(int y) const { return bytes.data() + static_cast<std::size_t>(y) * (width + 8); }
  std::uint8_t& at(int x, int y) { return bytes[static_cast<std::size_t>(y) * (width + 8) + x]; }
};

// The selector keeps one occupancy mask per level across frames; only the touched pixels are reset.
// Levels are processed in parallel where the reference order allows (same-level suppression, sub-pixel
// refinement), with results independent of the thread count.
class KeypointSelector {
 public:
  Keypoints select(const ScaleSpacePlan& plan, const ScaleSpaceBackend& backend,
                   const std::vector<std::vector<Candidate>>& candidates);

 private:
  std::vector<OccupancyMask> kept_;
  std::vector<Keypoints> per_level_;
};

// Keeps the `count` strongest keypoints (by response, ties in detection order), in detection order.
void keep_strongest(Keypoints& keypoints, std::size_t count);

}  // namespace kazeslam::scalespace
