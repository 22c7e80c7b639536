// Keypoint selection shared by all backends: suppression of weaker candidates within the keypoint radius
// on the same and the neighbouring levels, sub-pixel refinement, and the final strongest-N cut.
#pragma once

#include <vector>

#include "kazeslam/scalespace/backend.hpp"
#include "kazeslam/scalespace/keypoint.hpp"
#include "kazeslam/scalespace/plan.hpp"

namespace kazeslam::scalespace {

// Follows AKAZE's reference order exactly (reference.md section 1, step 8): within a level, candidates
// are visited in raster order and compared with the first kept candidate inside the radius-s window;
// then each level prunes the level below, and finally each level prunes the level above.
// The selector keeps one occupancy mask per level across frames; only the touched pixels are reset.
class KeypointSelector {
 public:
  Keypoints select(const ScaleSpacePlan& plan, const ScaleSpaceBackend& backend,
                   const std::vector<std::vector<Candidate>>& candidates);

 private:
  std::vector<cv::Mat1b> kept_;
};

// Keeps the `count` strongest keypoints (by response, ties in detection order), in detection order.
void keep_strongest(Keypoints& keypoints, std::size_t count);

}  // namespace kazeslam::scalespace
