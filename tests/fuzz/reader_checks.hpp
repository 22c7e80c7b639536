// The promises of what the readers return, checked by the fuzz targets of the readers that return it.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "kazeslam/eval/trajectory.hpp"
#include "kazeslam/io/calibration.hpp"

namespace kazeslam::fuzz {

// eval::Trajectory's: finite poses, unit quaternions, strictly increasing stamps.
inline void check_trajectory(const eval::Trajectory& trajectory, const std::string& what) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const eval::StampedPose& pose = trajectory[i];
    if (!std::isfinite(pose.stamp) || !pose.position.allFinite() || !pose.orientation.coeffs().allFinite()) {
      fail(what + ": pose " + std::to_string(i) + " is not finite");
    }
    if (std::abs(pose.orientation.norm() - 1.0) > 1e-12) {
      fail(what + ": pose " + std::to_string(i) + " has a quaternion of norm " +
           std::to_string(pose.orientation.norm()));
    }
    if (i > 0 && !(pose.stamp > trajectory[i - 1].stamp)) {
      fail(what + ": stamps not strictly increasing at pose " + std::to_string(i));
    }
  }
}

// A calibration reader's: what it returns passes io::validate.
inline void check_calibration(const io::Calibration& calibration, const std::string& what) {
  try {
    io::validate(calibration, what);
  } catch (const std::invalid_argument& error) {
    fail(std::string("read an invalid calibration: ") + error.what());
  }
}

}  // namespace kazeslam::fuzz
