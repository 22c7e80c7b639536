// A synthetic point world for the tracker tests: random 3-D points in a room, smooth known trajectories,
// noisy projections as detections, and a matcher that associates by the known point ids (bypassing patch
// matching), with a hook to displace some observations (outliers).
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/matcher.hpp"

namespace kazeslam::test {

// The TUM freiburg1 colour camera (reference.md section 3).
inline io::Calibration freiburg1_calibration() { return io::calibration_preset("fr1"); }

// Uniform random points in an axis-aligned box.
inline std::vector<Eigen::Vector3d> random_points(std::size_t count, const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                                                  std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points(count);
  for (auto& p : points) {
    for (int i = 0; i < 3; ++i) p[i] = low[i] + unit(random) * (high[i] - low[i]);
  }
  return points;
}

// A camera pose from yaw (about y) and pitch (about x), looking along +z at zero angles.
inline slam::CameraPose pose_from(const Eigen::Vector3d& position, double yaw, double pitch) {
  slam::CameraPose pose;
  pose.position = position;
  pose.rotation = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return pose;
}

// A smooth hand-held-like motion: sinusoids of a few seconds in position and a few degrees in angle.
inline slam::CameraPose wobbling_pose(double t) {
  constexpr double kTwoPi = 6.283185307179586;
  const Eigen::Vector3d position(0.5 * std::sin(kTwoPi * t / 10.0), 0.2 * std::sin(kTwoPi * t / 5.0),
                                 0.3 * (1.0 - std::cos(kTwoPi * t / 10.0)));
  return pose_from(position, 0.15 * std::sin(kTwoPi * t / 8.0), 0.1 * std::sin(kTwoPi * t / 6.0));
}

struct SyntheticFrame {
  std::vector<cv::KeyPoint> detections;                  // class_id = point index, random response
  std::unordered_map<int, Eigen::Vector2d> observations;  // point index -> noisy pixel
};

// Projects every point in front of the camera into the image, with Gaussian pixel noise.
inline SyntheticFrame observe(const std::vector<Eigen::Vector3d>& points, const slam::CameraPose& pose,
                              const slam::PinholeCamera& camera, double noise_std, std::mt19937_64& random) {
  std::normal_distribution<double> noise(0.0, noise_std);
  std::uniform_real_distribution<float> response(0.0f, 1.0f);
  SyntheticFrame frame;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::optional<Eigen::Vector2d> pixel = camera.project(pose.rotation.transpose() * (points[i] - pose.position));
    if (!pixel || !camera.in_image(*pixel)) continue;
    const Eigen::Vector2d noisy = *pixel + Eigen::Vector2d(noise(random), noise(random));
    if (!camera.in_image(noisy)) continue;
    const int id = static_cast<int>(i);
    frame.observations[id] = noisy;
    frame.detections.emplace_back(cv::Point2f(static_cast<float>(noisy.x()), static_cast<float>(noisy.y())), 7.0f, -1.0f,
                                  response(random), 0, id);
  }
  return frame;
}

// Data association by the known point ids; the test hook that replaces patch matching.
class KnownCorrespondences final : public slam::FeatureMatcher {
 public:
  void set_frame(const SyntheticFrame& frame) { observations_ = frame.observations; }
  // Moves the observation of `point` by `offset` pixels this frame.
  void displace(int point, const Eigen::Vector2d& offset) { observations_.at(point) += offset; }

  void add_feature(slam::FeatureId id, const cv::KeyPoint& keypoint, const Eigen::Vector3d&, const slam::CameraPose&,
                   const cv::Mat&) override {
    point_of_[id] = keypoint.class_id;
  }
  void remove_feature(slam::FeatureId id) override { point_of_.erase(id); }
  void remove_all_features() override { point_of_.clear(); }
  std::optional<Eigen::Vector2d> find(const slam::SearchRequest& request, const slam::CameraPose&,
                                      const cv::Mat&) const override {
    const auto feature = point_of_.find(request.id);
    if (feature == point_of_.end()) return std::nullopt;
    const auto observation = observations_.find(feature->second);
    if (observation == observations_.end()) return std::nullopt;
    return observation->second;
  }

  int point_of(slam::FeatureId id) const { return point_of_.at(id); }

 private:
  std::unordered_map<slam::FeatureId, int> point_of_;
  std::unordered_map<int, Eigen::Vector2d> observations_;
};

// A fixed textured image of the camera's size: the tracker needs a usable image even when it does not look at it.
inline cv::Mat textured_image(int width, int height) {
  cv::Mat image(height, width, CV_8U);
  cv::RNG rng(7);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

}  // namespace kazeslam::test
