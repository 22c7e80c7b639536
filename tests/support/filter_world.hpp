// A converging EKF of constant size for timing the filter, shared by bench_filter and the perf tests so
// that both time the same work: inverse-depth features started from random pixels of the TUM freiburg1
// camera, measured exactly from a camera that sways a few centimetres.
#pragma once

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "kazeslam/io/calibration.hpp"
#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/feature_init.hpp"
#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/propagation.hpp"
#include "kazeslam/slam/ransac.hpp"
#include "kazeslam/slam/state.hpp"

namespace kazeslam::test {

inline slam::PinholeCamera freiburg1_camera() {
  return slam::PinholeCamera(io::calibration_preset("fr1"));
}

// Points 2 to 6 m in front of a camera at the origin, each the start of an inverse-depth feature (so the
// covariance is correlated with the camera as in a real run).
struct FilterWorld {
  slam::FilterState state;
  std::vector<Eigen::Vector3d> points;
};

// `xyz` converts every feature to a Euclidean point.
inline FilterWorld make_filter_world(int features, bool xyz, const slam::PinholeCamera& camera) {
  FilterWorld world;
  world.state.covariance().diagonal().segment<6>(slam::camera_block::velocity).setConstant(0.025 * 0.025);
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> u(30.0, 610.0), v(30.0, 450.0), depth(2.0, 6.0);
  for (int i = 0; i < features; ++i) {
    const Eigen::Vector2d pixel(u(random), v(random));
    slam::add_inverse_depth_feature(world.state, pixel, camera, {}, 1.0, 0);
    world.points.push_back(*camera.back_project(pixel) * depth(random));
  }
  if (xyz) {
    std::vector<slam::FeatureId> ids;
    for (const slam::FeatureSlot& slot : world.state.features()) ids.push_back(slot.id);
    for (const slam::FeatureId id : ids) slam::convert_to_xyz(world.state, id);
  }
  return world;
}

// The first `count` features measured at the exact projections of their points from the true camera of
// frame k, which sways a few centimetres sideways (so every point stays in view however long the run).
inline std::vector<slam::Match> exact_matches(const FilterWorld& world, const slam::PinholeCamera& camera,
                                              std::size_t count, std::size_t k) {
  const double t = static_cast<double>(k);
  const Eigen::Vector3d position(0.05 * std::sin(0.1 * t), 0.02 * std::sin(0.07 * t), 0.0);
  std::vector<slam::Match> matches;
  for (std::size_t i = 0; i < world.points.size() && matches.size() < count; ++i) {
    const auto prediction = slam::predict_measurement(world.state, world.state.features()[i], camera, 1.0);
    const auto pixel = camera.project(world.points[i] - position);
    if (prediction && pixel) matches.push_back({*prediction, *pixel});
  }
  return matches;
}

// One frame of the filter with every feature measured: prediction, then the whole 1-point RANSAC update.
inline slam::RansacOutcome predict_and_ransac_update(FilterWorld& world, const slam::PinholeCamera& camera,
                                                     std::size_t frame, std::mt19937_64& random) {
  slam::propagate(world.state, 1.0, {});
  const std::vector<slam::Match> matches = exact_matches(world, camera, world.points.size(), frame);
  return slam::one_point_ransac_update(world.state, matches, camera, 1.0, {}, random);
}

}  // namespace kazeslam::test
