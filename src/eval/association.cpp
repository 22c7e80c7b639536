#include "kazeslam/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kazeslam::eval {

namespace {

struct Candidate {
  double difference;
  std::size_t first;
  std::size_t second;
};

void require_sorted(std::span<const double> stamps, const char* name) {
  if (!std::is_sorted(stamps.begin(), stamps.end())) {
    throw std::invalid_argument(std::string("associate: the ") + name + " stamps are not sorted ascending");
  }
}

}  // namespace

std::vector<StampPair> associate(std::span<const double> first, std::span<const double> second,
                                 const AssociationOptions& options) {
  if (!(options.max_difference > 0.0) || !std::isfinite(options.offset)) {
    throw std::invalid_argument("associate: the max difference must be positive and the offset finite, got " +
                                std::to_string(options.max_difference) + " s and " + std::to_string(options.offset) +
                                " s");
  }
  require_sorted(first, "first");
  require_sorted(second, "second");

  // For sorted lists the second stamps within reach of first[i] form a window that only moves forward,
  // so the candidates come from one sweep instead of all pairs.
  std::vector<Candidate> candidates;
  std::size_t window_begin = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    // The same expression as associate.py, so that pairs at the boundary are decided alike.
    const auto difference = [&](std::size_t j) { return std::abs(first[i] - (second[j] + options.offset)); };
    while (window_begin < second.size() && second[window_begin] + options.offset <= first[i] &&
           difference(window_begin) >= options.max_difference) {
      ++window_begin;
    }
    for (std::size_t j = window_begin; j < second.size(); ++j) {
      const double d = difference(j);
      if (d < options.max_difference) {
        candidates.push_back({d, i, j});
      } else if (second[j] + options.offset > first[i]) {
        break;
      }
    }
  }

  // Index order equals stamp order in sorted lists, which gives associate.py's tie-breaking.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.difference != b.difference) return a.difference < b.difference;
    if (a.first != b.first) return a.first < b.first;
    return a.second < b.second;
  });
  std::vector<bool> first_used(first.size(), false);
  std::vector<bool> second_used(second.size(), false);
  std::vector<StampPair> pairs;
  for (const Candidate& c : candidates) {
    if (first_used[c.first] || second_used[c.second]) continue;
    first_used[c.first] = true;
    second_used[c.second] = true;
    pairs.push_back({c.first, c.second});
  }
  std::sort(pairs.begin(), pairs.end(), [](const StampPair& a, const StampPair& b) { return a.first < b.first; });
  return pairs;
}

}  // namespace kazeslam::eval
