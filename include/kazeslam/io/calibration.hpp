// Pinhole camera calibration with OpenCV's radial-tangential distortion, read and written in the layout of
// ORB-SLAM's settings files (TUM1.yaml: `Camera.fx: 517.306408`, ...), and the TUM RGB-D cameras as presets.
#pragma once

#include <filesystem>
#include <span>
#include <string_view>

#include <opencv2/core/matx.hpp>

namespace kazeslam::io {

struct Calibration {
  double fx = 0.0;  // focal lengths and principal point, pixels
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double k1 = 0.0;  // distortion in OpenCV's order k1, k2, p1, p2, k3
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;
  int width = 0;  // image size, pixels
  int height = 0;
  double fps = 0.0;  // frames per second

  // [fx 0 cx; 0 fy cy; 0 0 1], for cv::undistort, cv::projectPoints and friends.
  cv::Matx33d camera_matrix() const;
  // (k1, k2, p1, p2, k3) as OpenCV's distortion vector.
  cv::Vec<double, 5> distortion() const;

  bool operator==(const Calibration&) const = default;
};

// Throws std::invalid_argument "CONTEXT: FIELD ..." when a value is not finite, the focal lengths, the image
// size or the frame rate are not positive.
void validate(const Calibration& calibration, std::string_view context);

// The TUM RGB-D colour cameras: "fr1", "fr2" (640x480, 30 Hz, with their distortion) and "fr3" (images
// already undistorted). Throws std::invalid_argument listing the known names for any other name.
Calibration calibration_preset(std::string_view name);
std::span<const std::string_view> calibration_preset_names();

// Reads the ORB-SLAM layout, top-level `key: value` lines (a leading "%YAML:1.0", comments and every other
// key are skipped): Camera.fx, .fy, .cx, .cy, .k1, .k2, .p1, .p2, .width, .height, .fps are required;
// Camera.k3 defaults to 0 because ORB-SLAM's files for four-coefficient cameras (EuRoC.yaml) leave it out.
// Throws std::runtime_error naming the file, and the line and key where there is one, when the file is
// missing, a key is missing or given twice, a value is not a finite number, not an integer where one is
// needed, or fails validate().
Calibration read_calibration_yaml(const std::filesystem::path& path);

// Writes the layout read_calibration_yaml() reads, with every value in its shortest exact decimal form.
// Throws std::invalid_argument for a calibration that fails validate(), std::runtime_error on a write error.
void write_calibration_yaml(const std::filesystem::path& path, const Calibration& calibration);

// A preset name or else the path of a YAML file: what a user types after --calibration.
Calibration load_calibration(std::string_view preset_or_yaml_path);

}  // namespace kazeslam::io
