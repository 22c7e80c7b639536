#include "kazeslam/io/calibration.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <locale>
#include <optional>
#include <stdexcept>
#include <string>

#include "io/calibration_checks.hpp"
#include "io/text_lines.hpp"
#include "io/yaml_entries.hpp"

namespace kazeslam::io {

namespace {

constexpr std::array<std::string_view, 3> kPresetNames = {"fr1", "fr2", "fr3"};

// reference.md section 3: the TUM RGB-D colour cameras; freiburg3 images are distributed undistorted.
// Fields in declaration order: fx, fy, cx, cy; k1, k2, p1, p2, k3; width, height; fps.
constexpr std::array<Calibration, 3> kPresets = {{
    {517.306408, 516.469215, 318.643040, 255.313989,  //
     0.262383, -0.953104, -0.005358, 0.002628, 1.163314, 640, 480, 30.0},
    {520.908620, 521.007327, 325.141442, 249.701764,  //
     0.231222, -0.784899, -0.003257, -0.000105, 0.917205, 640, 480, 30.0},
    {535.4, 539.2, 320.1, 247.6, 0.0, 0.0, 0.0, 0.0, 0.0, 640, 480, 30.0},
}};

constexpr std::string_view kKeyPrefix = "Camera.";

std::string key_of(std::string_view field) { return std::string(kKeyPrefix).append(field); }

// The keys of ORB-SLAM's settings that hold a calibration, in the order of Calibration's fields.
constexpr std::array<std::string_view, 12> kYamlKeys = {"Camera.fx", "Camera.fy",    "Camera.cx",    "Camera.cy",
                                                        "Camera.k1", "Camera.k2",    "Camera.p1",    "Camera.p2",
                                                        "Camera.k3", "Camera.width", "Camera.height", "Camera.fps"};

// Reals keep a decimal point so that the file reads as ORB-SLAM's own, where every parameter is a float.
std::string format_real(double value) {
  std::string text = detail::format_number(value);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

}  // namespace

namespace detail {

std::optional<CalibrationProblem> find_calibration_problem(const Calibration& c) {
  struct Check {
    std::string_view field;
    double value;
    bool must_be_positive;
  };
  const std::array<Check, 12> checks = {{{"fx", c.fx, true},
                                          {"fy", c.fy, true},
                                          {"cx", c.cx, false},
                                          {"cy", c.cy, false},
                                          {"k1", c.k1, false},
                                          {"k2", c.k2, false},
                                          {"p1", c.p1, false},
                                          {"p2", c.p2, false},
                                          {"k3", c.k3, false},
                                          {"width", static_cast<double>(c.width), true},
                                          {"height", static_cast<double>(c.height), true},
                                          {"fps", c.fps, true}}};
  for (const Check& check : checks) {
    if (!std::isfinite(check.value)) return CalibrationProblem{check.field, "is not finite"};
    if (check.must_be_positive && !(check.value > 0.0)) {
      return CalibrationProblem{check.field, "must be positive (got " + format_number(check.value) + ")"};
    }
  }
  return std::nullopt;
}

std::optional<int> whole_number(double value) {
  // NaN fails every comparison, so it lands here too.
  if (!(value == std::floor(value) && std::abs(value) <= std::numeric_limits<int>::max())) return std::nullopt;
  return static_cast<int>(value);
}

}  // namespace detail

cv::Matx33d Calibration::camera_matrix() const { return {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0}; }

cv::Vec<double, 5> Calibration::distortion() const { return {k1, k2, p1, p2, k3}; }

void validate(const Calibration& calibration, std::string_view context) {
  if (const auto problem = detail::find_calibration_problem(calibration)) {
    throw std::invalid_argument(std::string(context) + ": " + std::string(problem->field) + " " + problem->reason);
  }
}

Calibration calibration_preset(std::string_view name) {
  for (std::size_t i = 0; i < kPresetNames.size(); ++i) {
    if (name == kPresetNames[i]) return kPresets[i];
  }
  std::string known;
  for (std::string_view preset : kPresetNames) known.append(known.empty() ? "" : ", ").append(preset);
  throw std::invalid_argument("unknown calibration preset '" + std::string(name) + "' (known: " + known + ")");
}

std::span<const std::string_view> calibration_preset_names() { return kPresetNames; }

Calibration read_calibration_yaml(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) {
    throw std::runtime_error("calibration file " + path.string() + " is a directory, not a YAML file");
  }
  const detail::YamlEntries yaml(path, kYamlKeys, "calibration file");
  const auto real = [&](std::string_view field) { return yaml.number(key_of(field)); };
  const auto integer = [&](std::string_view field) {
    const double value = real(field);
    const std::optional<int> whole = detail::whole_number(value);
    if (!whole) throw yaml.error(key_of(field), "not an integer (got " + detail::format_number(value) + ")");
    return *whole;
  };
  Calibration c;
  c.fx = real("fx");
  c.fy = real("fy");
  c.cx = real("cx");
  c.cy = real("cy");
  c.k1 = real("k1");
  c.k2 = real("k2");
  c.p1 = real("p1");
  c.p2 = real("p2");
  c.k3 = yaml.number(key_of("k3"), 0.0);
  c.width = integer("width");
  c.height = integer("height");
  c.fps = real("fps");
  if (const auto problem = detail::find_calibration_problem(c)) {
    throw yaml.error(key_of(problem->field), problem->reason);
  }
  return c;
}

void write_calibration_yaml(const std::filesystem::path& path, const Calibration& c) {
  validate(c, "calibration for " + path.string());
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write calibration file " + path.string());
  out.imbue(std::locale::classic());
  // Written as text in ORB-SLAM's layout: cv::FileStorage refuses to write keys with a '.'.
  out << "%YAML:1.0\n\n# Pinhole camera, distortion in OpenCV's order (k1, k2, p1, p2, k3)\n";
  const std::pair<std::string_view, double> reals[] = {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy},
                                                       {"k1", c.k1}, {"k2", c.k2}, {"p1", c.p1}, {"p2", c.p2},
                                                       {"k3", c.k3}};
  for (const auto& [field, value] : reals) out << key_of(field) << ": " << format_real(value) << '\n';
  out << key_of("width") << ": " << c.width << '\n'
      << key_of("height") << ": " << c.height << '\n'
      << key_of("fps") << ": " << format_real(c.fps) << '\n';
  out.flush();
  if (!out) throw std::runtime_error("error while writing calibration file " + path.string());
}

Calibration load_calibration(std::string_view preset_or_yaml_path) {
  for (std::string_view preset : kPresetNames) {
    if (preset_or_yaml_path == preset) return calibration_preset(preset);
  }
  return read_calibration_yaml(std::filesystem::path(preset_or_yaml_path));
}

}  // namespace kazeslam::io
