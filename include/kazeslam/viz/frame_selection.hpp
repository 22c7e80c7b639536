// Which frames of a run get an overlay: all of them, or those a list of frames and ranges names, as the
// command line's --viz-frames takes it.
#pragma once

#include <cstddef>
#include <limits>
#include <string_view>
#include <vector>

namespace kazeslam::viz {

class FrameSelection {
 public:
  FrameSelection() = default;  // every frame

  // Comma-separated parts, each a frame N, a range A-B (both included), A- (A to the end), and either
  // range with a step: A-B/S, A-/S ("0-/10": every tenth frame). Throws std::invalid_argument naming the
  // part that is not one of these.
  static FrameSelection parse(std::string_view spec);

  bool contains(std::size_t frame) const;

 private:
  struct Range {
    std::size_t first = 0;
    std::size_t last = std::numeric_limits<std::size_t>::max();
    std::size_t step = 1;
  };
  std::vector<Range> ranges_;  // empty: every frame
};

}  // namespace kazeslam::viz
