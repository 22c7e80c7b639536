// The built-in camera path: sums of sinusoids for the slow wandering and the tremor of a hand, plus
// quick turns of the heading shaped by a quintic smooth step (continuous angular acceleration).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "kazeslam/render/sequence.hpp"
#include "random.hpp"

namespace kazeslam::render {

namespace {

constexpr double kRate = 100.0;  // poses per second, the rate of TUM's motion capture
constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kPeakTurnRate = 150.0 * kDegree;  // rad/s at the middle of a quick turn
// The quintic smooth step 10x^3 - 15x^4 + 6x^5 rises with slope 15/8 at its middle.
constexpr double kSmoothStepPeakSlope = 15.0 / 8.0;

struct Wave {
  double amplitude;
  double frequency;  // Hz
  double phase;
  double at(double t) const { return amplitude * std::sin(2.0 * std::numbers::pi * frequency * t + phase); }
};

struct Turn {
  double start;
  double duration;
  double angle;
  double at(double t) const {
    const double x = std::clamp((t - start) / duration, 0.0, 1.0);
    return angle * x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
  }
};

// A slow swing, a faster sway, and a hand tremor, each with its own random frequency and phase.
class Motion {
 public:
  Motion(detail::Random& random, double slow, double sway, double tremor) {
    waves_.push_back({slow, random.uniform(0.04, 0.08), random.uniform(0.0, 2.0 * std::numbers::pi)});
    waves_.push_back({sway, random.uniform(0.15, 0.3), random.uniform(0.0, 2.0 * std::numbers::pi)});
    waves_.push_back({tremor, random.uniform(3.0, 6.0), random.uniform(0.0, 2.0 * std::numbers::pi)});
  }
  double at(double t) const {
    double sum = 0.0;
    for (const Wave& wave : waves_) sum += wave.at(t);
    return sum;
  }

 private:
  std::vector<Wave> waves_;
};

}  // namespace

eval::Trajectory procedural_trajectory(double duration_s, std::uint64_t seed) {
  if (!(duration_s >= 1.0 && duration_s <= kMaxProceduralSeconds)) {
    throw std::invalid_argument("the procedural path needs a duration of 1 to " +
                                std::to_string(static_cast<int>(kMaxProceduralSeconds)) + " s, got " +
                                std::to_string(duration_s));
  }
  detail::Random random(detail::hash_combine(seed, 0x70617468ULL));
  const Motion x(random, 0.45, 0.15, 0.002);
  const Motion y(random, 0.45, 0.15, 0.002);
  const Motion z(random, 0.08, 0.04, 0.002);
  const Motion heading(random, 0.5, 0.15, 0.2 * kDegree);
  const Motion pitch(random, 0.1, 0.05, 0.2 * kDegree);
  const Motion roll(random, 0.05, 0.03, 0.1 * kDegree);
  const double initial_heading = random.uniform(0.0, 2.0 * std::numbers::pi);

  std::vector<Turn> turns;
  for (double start = random.uniform(1.0, 3.0); start < duration_s; start += random.uniform(3.0, 6.0)) {
    const double angle = random.uniform(40.0, 90.0) * kDegree * (random.coin() ? 1.0 : -1.0);
    turns.push_back({start, std::abs(angle) * kSmoothStepPeakSlope / kPeakTurnRate, angle});
  }

  // The camera looking along +x with z up: its x (right) is world -y, its y (down) world -z.
  Eigen::Matrix3d level;
  level << 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0;
  constexpr double kEyeHeight = 1.5;
  constexpr double kLookDown = 10.0 * kDegree;

  eval::Trajectory trajectory;
  const auto count = static_cast<long long>(std::floor(duration_s * kRate));
  for (long long k = 0; k <= count; ++k) {
    const double t = static_cast<double>(k) / kRate;
    double yaw = initial_heading + heading.at(t);
    for (const Turn& turn : turns) yaw += turn.at(t);
    // Looking down turns the optical axis towards the image's y (down) axis: a negative angle about x.
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * level *
        Eigen::AngleAxisd(-(kLookDown + pitch.at(t)), Eigen::Vector3d::UnitX()).toRotationMatrix() *
        Eigen::AngleAxisd(roll.at(t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    eval::StampedPose pose;
    pose.stamp = t;
    pose.position = Eigen::Vector3d(x.at(t), y.at(t), kEyeHeight + z.at(t));
    pose.orientation = Eigen::Quaterniond(rotation).normalized();
    trajectory.push_back(pose);
  }
  return trajectory;
}

}  // namespace kazeslam::render
