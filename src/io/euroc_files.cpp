// EuRoC's sensor.yaml and ground-truth CSV.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/calibration_checks.hpp"
#include "io/text_lines.hpp"
#include "kazeslam/io/euroc.hpp"

namespace kazeslam::io {

namespace fs = std::filesystem;

namespace {

struct YamlEntry {
  std::string value;  // the text after "key:", a multi-line list joined into one line
  std::size_t line = 0;
};

std::string_view without_comment(std::string_view line) { return line.substr(0, line.find('#')); }

// The top-level `key: value` entries among `keys`. Nested entries (indented) and everything else are
// skipped, which is what lets this read the matrices and tags that cv::FileStorage trips over.
std::map<std::string, YamlEntry, std::less<>> read_top_level_entries(const fs::path& path,
                                                                     std::span<const std::string_view> keys) {
  if (!fs::is_regular_file(path)) throw std::runtime_error("file not found: " + path.string());
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::map<std::string, YamlEntry, std::less<>> entries;
  std::string line;
  std::size_t line_number = 0;
  const auto where = [&](std::size_t at) { return path.string() + ":" + std::to_string(at) + ": "; };
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view content = without_comment(line);
    const std::size_t colon = content.find(':');
    if (content.empty() || content.front() == ' ' || content.front() == '\t' || colon == std::string_view::npos) {
      continue;
    }
    const std::string key(detail::trim(content.substr(0, colon)));  // `line` is reused for a list's next lines
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) continue;
    if (const auto previous = entries.find(key); previous != entries.end()) {
      throw std::runtime_error(where(line_number) + key + " given twice (also on line " +
                               std::to_string(previous->second.line) + ")");
    }
    YamlEntry entry{std::string(detail::trim(content.substr(colon + 1))), line_number};
    if (entry.value.starts_with('[')) {
      while (entry.value.find(']') == std::string::npos) {
        if (!std::getline(in, line)) {
          throw std::runtime_error(where(entry.line) + key + ": list not closed with ']'");
        }
        ++line_number;
        entry.value.append(" ").append(detail::trim(without_comment(line)));
      }
    }
    entries.emplace(key, std::move(entry));
  }
  if (in.bad()) throw std::runtime_error("error while reading " + path.string());
  return entries;
}

class SensorYaml {
 public:
  SensorYaml(const fs::path& path, std::span<const std::string_view> keys)
      : path_(path), entries_(read_top_level_entries(path, keys)) {}

  const YamlEntry* find(std::string_view key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second;
  }

  const YamlEntry& require(std::string_view key) const {
    if (const YamlEntry* entry = find(key)) return *entry;
    throw std::runtime_error(path_.string() + ": missing key " + std::string(key));
  }

  std::runtime_error error(std::string_view key, const std::string& problem) const {
    const YamlEntry* entry = find(key);
    const std::string line = entry ? ":" + std::to_string(entry->line) : "";
    return std::runtime_error(path_.string() + line + ": " + std::string(key) + ": " + problem);
  }

  // `[a, b, ...]` with `min_count` to `max_count` numbers.
  std::vector<double> numbers(std::string_view key, std::size_t min_count, std::size_t max_count,
                              std::string_view meaning) const {
    const std::string& value = require(key).value;
    const auto expected = [&] {
      return "expected " + std::to_string(min_count) +
             (max_count > min_count ? " or " + std::to_string(max_count) : std::string()) + " numbers " +
             std::string(meaning) + ", found ";
    };
    if (!value.starts_with('[') || !value.ends_with(']')) throw error(key, expected() + "'" + value + "'");
    std::vector<double> result;
    try {
      for (std::string_view field : detail::split_commas(std::string_view(value).substr(1, value.size() - 2))) {
        result.push_back(detail::parse_number(field, key));
      }
    } catch (const detail::LineError& e) {
      throw error(key, e.what());
    }
    if (result.size() < min_count || result.size() > max_count) {
      throw error(key, expected() + std::to_string(result.size()));
    }
    return result;
  }

  double number(std::string_view key) const {
    try {
      return detail::parse_number(require(key).value, key);
    } catch (const detail::LineError& e) {
      throw error(key, e.what());
    }
  }

  // A word that must be one of `accepted` when the key is present.
  void check_word(std::string_view key, std::span<const std::string_view> accepted) const {
    const YamlEntry* entry = find(key);
    if (!entry) return;
    if (std::find(accepted.begin(), accepted.end(), entry->value) != accepted.end()) return;
    throw error(key, "'" + entry->value + "' is not supported (only " + std::string(accepted.front()) + ")");
  }

 private:
  fs::path path_;
  std::map<std::string, YamlEntry, std::less<>> entries_;
};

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
  const SensorYaml yaml(sensor_yaml, kSensorKeys);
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
    if (!(value == std::floor(value) && std::abs(value) <= std::numeric_limits<int>::max())) {
      throw yaml.error("resolution",
                       std::string(field) + " is not an integer (got " + detail::format_number(value) + ")");
    }
    return static_cast<int>(value);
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
