// Stamped camera poses in the TUM RGB-D format: one `timestamp tx ty tz qx qy qz qw` line per pose, the
// position of the optical centre and the orientation of the camera in the world frame.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kazeslam::eval {

struct StampedPose {
  double stamp = 0.0;  // seconds
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // unit norm
};

// Poses with strictly increasing stamps.
using Trajectory = std::vector<StampedPose>;

// Reads a TUM trajectory file; '#' comment lines and blank lines are skipped and the quaternions are
// normalised. Throws std::runtime_error naming the file (and `file:line` for a bad line) when the file
// does not exist or cannot be read, a line does not hold exactly eight finite numbers, a quaternion has
// zero norm or the stamps are not strictly increasing.
Trajectory read_tum_trajectory(const std::filesystem::path& path);

// Writes the trajectory in the TUM format: stamps with 6 decimals (microseconds), positions and
// quaternions with 9 significant digits. Throws std::invalid_argument naming the poses, before writing
// anything, when two stamps are less than a microsecond apart (they would print as one), and
// std::runtime_error naming the file on a write error.
void write_tum_trajectory(const std::filesystem::path& path, const Trajectory& trajectory);

// The pose at `stamp`: positions interpolated linearly, orientations by slerp between the two poses
// around it. Nothing when the stamp lies outside [first stamp, last stamp] or the trajectory is empty.
std::optional<StampedPose> interpolate(const Trajectory& trajectory, double stamp);

// The stamps of the poses, in order (the input of associate()).
std::vector<double> stamps_of(const Trajectory& trajectory);

}  // namespace kazeslam::eval
