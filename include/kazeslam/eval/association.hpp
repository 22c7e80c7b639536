// Pairing of two stamp lists, as TUM's associate.py does it (the first evaluation step of evaluate_ate.py).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace kazeslam::eval {

struct AssociationOptions {
  double max_difference = 0.02;  // seconds; pairs need |first - (second + offset)| < max_difference
  double offset = 0.0;           // seconds added to the second list's stamps
};

// Indices into the first and the second stamp list.
struct StampPair {
  std::size_t first = 0;
  std::size_t second = 0;
  friend bool operator==(const StampPair&, const StampPair&) = default;
};

// Greedy association: of all candidate pairs within the max difference, the closest ones are taken first
// and each stamp is used at most once; ties go to the smaller first stamp, then the smaller second stamp.
// Returns the pairs sorted by first stamp. Both lists must be sorted ascending (std::invalid_argument
// otherwise). Runs in O(n log n) for candidate counts proportional to the list sizes.
std::vector<StampPair> associate(std::span<const double> first, std::span<const double> second,
                                 const AssociationOptions& options = {});

}  // namespace kazeslam::eval
