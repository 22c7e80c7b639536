// The validity rules of a Calibration, for readers that name the offending field in their own terms.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "kazeslam/io/calibration.hpp"

namespace kazeslam::io::detail {

struct CalibrationProblem {
  std::string_view field;  // the member's name: "fx", "width", ...
  std::string reason;      // "must be positive (got -1)"
};

// The first field that no camera can have, in declaration order; nothing when all are usable.
std::optional<CalibrationProblem> find_calibration_problem(const Calibration& calibration);

// `value` as an int when it is a whole number within int's range; nothing for fractions, NaN and
// values beyond the range (an image size read as a number).
std::optional<int> whole_number(double value);

}  // namespace kazeslam::io::detail
