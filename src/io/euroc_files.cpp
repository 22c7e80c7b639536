// EuRoC's sensor.yaml and ground-truth CSV.
#include <array>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/calibration_checks.hpp"
#include "io/text_lines.hpp"
#include "io/yaml_entries.hpp"
#include "kazeslam/io/euroc.hpp"

namespace kazeslam::io {

namespace fs = std::filesystem;

namespace {

// The sensor.yaml key that holds each Calibration member.
std::string_view key_of_field(std::string_view field) {
  if (field == "fx" || field == "fy" || field == "cx" || field == "cy") return "intrinsics";
  if (field == "width" || field == "height") return "resolution";
  if (field == "fps") return "rate_hz";
  return "distortion_coefficients";
}

constexpr std::array<std::string_view, 6> kSensorKeys = {"intrinsics", "distortion_coefficients", "resolution",
                                                         "rate_hz",    "camera_model",            "distortion_model"};
constexpr std::array<std::string_view, 1> kCameraModels = {"pinhole"};
constexpr std::array<std::string_view, 2> kDistortionModels = {"radial-tangential", "radtan"};

constexpr std::array<const char*, 8> kGroundTruthFields = {"timestamp [ns]", "p_x", "p_y", "p_z",
                                                           "q_w",            "q_x", "q_y", "q_z"};
constexpr double kMinQuaternionNorm = 1e-9;  // below it a quaternion has no direction to normalise

}  // namespace

Calibration read_euroc_camera(const fs::path& sensor_yaml) {
  const detail::YamlEntries yaml(sensor_yaml, kSensorKeys, "file");
  yaml.check_word("camera_model", kCameraModels);
  yaml.check_word("distortion_model", kDistortionModels);
  const std::vector<double> intrinsics = yaml.numbers("intrinsics", 4, 4, "[fu, fv, cu, cv]");
  const std::vector<double> distortion = yaml.numbers("distortion_coefficients", 4, 5, "[k1, k2, p1, p2(, k3)]");
  const std::vector<double> resolution = yaml.numbers("resolution", 2, 2, "[width, height]");
  Calibration c;
  c.fx = intrinsics[0];
  c.fy = intrinsics[1];
  c.cx = intrinsics[2];
  c.cy = intrinsics[3];
  c.k1 = distortion[0];
  c.k2 = distortion[1];
  c.p1 = distortion[2];
  c.p2 = distortion[3];
  c.k3 = distortion.size() > 4 ? distortion[4] : 0.0;
  const auto pixels = [&](double value, std::string_view field) {
    const std::optional<int> whole = detail::whole_number(value);
    if (!whole) {
      throw yaml.error("resolution",
                       std::string(field) + " is not an integer (got " + detail::format_number(value) + ")");
    }
    return *whole;
  };
  c.width = pixels(resolution[0], "width");
  c.height = pixels(resolution[1], "height");
  c.fps = yaml.number("rate_hz");
  if (const auto problem = detail::find_calibration_problem(c)) {
    throw yaml.error(key_of_field(problem->field), std::string(problem->field) + " " + problem->reason);
  }
  return c;
}

eval::Trajectory read_euroc_ground_truth(const fs::path& csv) {
  eval::Trajectory trajectory;
  detail::StampOrder order;
  detail::for_each_data_line(csv, [&](std::string_view line, std::size_t line_number) {
    const std::vector<std::string_view> fields = detail::split_commas(line);
    if (fields.size() < kGroundTruthFields.size()) {
      throw detail::LineError("expected at least 8 values (timestamp [ns], p x y z, q w x y z), found " +
                              std::to_string(fields.size()));
    }
    eval::StampedPose pose;
    pose.stamp = detail::seconds_from_nanoseconds(detail::parse_integer(fields[0], kGroundTruthFields[0]));
    std::array<double, 7> values{};
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = detail::parse_number(fields[i + 1], kGroundTruthFields[i + 1]);
    }
    pose.position = Eigen::Vector3d(values[0], values[1], values[2]);
    pose.orientation = Eigen::Quaterniond(values[3], values[4], values[5], values[6]);  // w first, as the file
    const double norm = pose.orientation.coeffs().stableNorm();  // norm() overflows beyond 1e154
    if (norm < kMinQuaternionNorm) throw detail::LineError("zero-norm quaternion");
    pose.orientation.coeffs() /= norm;
    order.check(pose.stamp, line_number);
    trajectory.push_back(pose);
  });
  return trajectory;
}

}  // namespace kazeslam::io
