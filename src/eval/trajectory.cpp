#include "kazeslam/eval/trajectory.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace kazeslam::eval {

namespace {

constexpr std::array<const char*, 8> kFieldNames = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};

// Below this norm a quaternion carries no direction to normalise; TUM's scripts treat it as invalid too.
constexpr double kMinQuaternionNorm = 1e-9;

class LineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t pos = 0;
  while (true) {
    pos = line.find_first_not_of(" \t\r", pos);
    if (pos == std::string_view::npos) break;
    const std::size_t end = std::min(line.find_first_of(" \t\r", pos), line.size());
    fields.push_back(line.substr(pos, end - pos));
    pos = end;
  }
  return fields;
}

double parse_field(std::string_view text, std::size_t field) {
  // from_chars rejects the explicit '+' sign that other writers (and Python's float()) accept.
  std::string_view digits = text;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  const auto fail = [&](const char* problem) {
    std::string message(problem);
    message.append(": '").append(text).append("' (").append(kFieldNames[field]).append(")");
    return LineError(message);
  };
  if (error == std::errc::result_out_of_range) throw fail("value out of range");
  if (error != std::errc() || end != digits.data() + digits.size()) throw fail("not a number");
  if (!std::isfinite(value)) throw fail("non-finite value");
  return value;
}

StampedPose parse_pose(std::string_view line) {
  const std::vector<std::string_view> fields = split_whitespace(line);
  if (fields.size() != kFieldNames.size()) {
    throw LineError("expected 8 values (timestamp tx ty tz qx qy qz qw), found " + std::to_string(fields.size()));
  }
  std::array<double, 8> values{};
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = parse_field(fields[i], i);
  StampedPose pose;
  pose.stamp = values[0];
  pose.position = Eigen::Vector3d(values[1], values[2], values[3]);
  // Eigen's constructor takes w first; the file stores it last.
  pose.orientation = Eigen::Quaterniond(values[7], values[4], values[5], values[6]);
  // The scaled norm: the plain one overflows to infinity for components beyond 1e154, and the division
  // would then read a valid direction as the zero quaternion.
  const double norm = pose.orientation.coeffs().stableNorm();
  if (norm < kMinQuaternionNorm) throw LineError("zero-norm quaternion");
  pose.orientation.coeffs() /= norm;
  return pose;
}

bool is_blank_or_comment(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first == std::string_view::npos || line[first] == '#';
}

std::string format_stamp(double stamp) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::setprecision(17) << stamp;
  return out.str();
}

}  // namespace

Trajectory read_tum_trajectory(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("trajectory file not found: " + path.string());
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open trajectory file " + path.string());
  Trajectory trajectory;
  std::string line;
  std::size_t line_number = 0;
  std::size_t previous_line = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (is_blank_or_comment(line)) continue;
    try {
      StampedPose pose = parse_pose(line);
      if (!trajectory.empty() && !(pose.stamp > trajectory.back().stamp)) {
        throw LineError("stamp " + format_stamp(pose.stamp) + " does not follow stamp " +
                        format_stamp(trajectory.back().stamp) + " of line " + std::to_string(previous_line) +
                        " (stamps must be strictly increasing)");
      }
      trajectory.push_back(pose);
      previous_line = line_number;
    } catch (const LineError& e) {
      throw std::runtime_error(path.string() + ":" + std::to_string(line_number) + ": " + e.what());
    }
  }
  if (in.bad()) throw std::runtime_error("error while reading trajectory file " + path.string());
  return trajectory;
}

void write_tum_trajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  // The stamps as written, checked before the file is touched: two poses less than a microsecond apart
  // would print as one stamp, a file that read_tum_trajectory refuses (found by the fuzz target
  // tests/fuzz/fuzz_tum_trajectory.cpp).
  std::vector<std::string> stamps;
  stamps.reserve(trajectory.size());
  double previous_read = 0.0;  // what the reader makes of the previous stamp's text
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    std::ostringstream text;
    text.imbue(std::locale::classic());
    text << std::fixed << std::setprecision(6) << trajectory[i].stamp;
    stamps.push_back(text.str());
    const double read = parse_field(stamps[i], 0);
    if (i > 0 && !(read > previous_read)) {
      throw std::invalid_argument("trajectory for " + path.string() + ": poses " + std::to_string(i - 1) + " and " +
                                  std::to_string(i) + " (stamps " + stamps[i - 1] + " and " + stamps[i] +
                                  ") are not a microsecond apart, the precision of the TUM format's stamps");
    }
    previous_read = read;
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write trajectory file " + path.string());
  out.imbue(std::locale::classic());
  out << "# timestamp tx ty tz qx qy qz qw\n" << std::setprecision(9);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Eigen::Vector3d& p = trajectory[i].position;
    const Eigen::Quaterniond& q = trajectory[i].orientation;
    out << stamps[i] << ' ' << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z()
        << ' ' << q.w() << '\n';
  }
  out.flush();
  if (!out) throw std::runtime_error("error while writing trajectory file " + path.string());
}

std::optional<StampedPose> interpolate(const Trajectory& trajectory, double stamp) {
  if (trajectory.empty() || !(stamp >= trajectory.front().stamp && stamp <= trajectory.back().stamp)) {
    return std::nullopt;
  }
  const auto after = std::upper_bound(trajectory.begin(), trajectory.end(), stamp,
                                      [](double s, const StampedPose& pose) { return s < pose.stamp; });
  if (after == trajectory.end()) return trajectory.back();  // stamp == last stamp
  const StampedPose& before = *(after - 1);
  const double t = (stamp - before.stamp) / (after->stamp - before.stamp);
  StampedPose pose;
  pose.stamp = stamp;
  pose.position = (1.0 - t) * before.position + t * after->position;
  pose.orientation = before.orientation.slerp(t, after->orientation);
  return pose;
}

std::vector<double> stamps_of(const Trajectory& trajectory) {
  std::vector<double> stamps;
  stamps.reserve(trajectory.size());
  for (const StampedPose& pose : trajectory) stamps.push_back(pose.stamp);
  return stamps;
}

}  // namespace kazeslam::eval
