#include "kazeslam/viz/frame_selection.hpp"

#include <algorithm>
#include <charconv>
#include <optional>
#include <stdexcept>
#include <string>

namespace kazeslam::viz {

namespace {

std::optional<std::size_t> parse_count(std::string_view text) {
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

FrameSelection FrameSelection::parse(std::string_view spec) {
  FrameSelection selection;
  std::size_t begin = 0;
  while (begin <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', begin), spec.size());
    const std::string_view part = spec.substr(begin, comma - begin);
    const auto invalid = [&] {
      return std::invalid_argument("frame selection '" + std::string(spec) + "': '" + std::string(part) +
                                   "' is not a frame N, a range A-B or A-, or a range with a step A-B/S or A-/S");
    };
    Range range;
    const std::size_t slash = part.find('/');
    const std::string_view frames = part.substr(0, slash);
    if (slash != std::string_view::npos) {
      const std::optional<std::size_t> step = parse_count(part.substr(slash + 1));
      if (!step || *step == 0) throw invalid();
      range.step = *step;
    }
    const std::size_t dash = frames.find('-');
    const std::optional<std::size_t> first = parse_count(frames.substr(0, dash));
    if (!first) throw invalid();
    range.first = *first;
    if (dash == std::string_view::npos) {
      if (slash != std::string_view::npos) throw invalid();  // a step needs a range
      range.last = range.first;
    } else if (dash + 1 < frames.size()) {
      const std::optional<std::size_t> last = parse_count(frames.substr(dash + 1));
      if (!last || *last < range.first) throw invalid();
      range.last = *last;
    }
    selection.ranges_.push_back(range);
    begin = comma + 1;
  }
  return selection;
}

bool FrameSelection::contains(std::size_t frame) const {
  if (ranges_.empty()) return true;
  return std::any_of(ranges_.begin(), ranges_.end(), [&](const Range& r) {
    return frame >= r.first && frame <= r.last && (frame - r.first) % r.step == 0;
  });
}

}  // namespace kazeslam::viz
