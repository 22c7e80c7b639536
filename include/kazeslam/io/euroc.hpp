// The EuRoC MAV dataset's own files (ASL layout), readable without opening a whole sequence.
#pragma once

#include <filesystem>

#include "kazeslam/eval/trajectory.hpp"
#include "kazeslam/io/calibration.hpp"

namespace kazeslam::io {

// mav0/cam0/sensor.yaml: intrinsics [fu, fv, cu, cv], distortion_coefficients [k1, k2, p1, p2] (a fifth, k3,
// is accepted), resolution [width, height], rate_hz. The file is YAML 1.0 with constructs cv::FileStorage
// rejects, so only these keys are read, line by line (lists may span lines; '#' starts a comment).
// camera_model must be pinhole and distortion_model radial-tangential (or radtan) when given. Throws
// std::runtime_error naming `file:line` and the key for a missing key, a wrong count, a bad number or a
// value that fails validate().
Calibration read_euroc_camera(const std::filesystem::path& sensor_yaml);

// mav0/state_groundtruth_estimate0/data.csv: `timestamp [ns], p x y z, q w x y z, ...` per line. Stamps are
// converted to seconds and the quaternions reordered and normalised; the poses are those of the body (IMU)
// frame, as the file gives them. Throws std::runtime_error naming `file:line` for a short or malformed line,
// a zero quaternion or stamps that do not strictly increase.
eval::Trajectory read_euroc_ground_truth(const std::filesystem::path& csv);

}  // namespace kazeslam::io
