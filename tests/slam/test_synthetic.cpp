// The whole tracker in a synthetic point world with data association by known ids: accuracy after Sim(3)
// alignment, rejection of injected outliers by 1-point RANSAC, and a long run that must stay finite,
// symmetric PSD and bounded in size.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <set>

#include <Eigen/Eigenvalues>

#include "kazeslam/eval/ate.hpp"
#include "kazeslam/slam/tracker.hpp"
#include "synthetic_world.hpp"

namespace kazeslam::slam {
namespace {

constexpr double kFrameRate = 30.0;
constexpr double kPixelNoise = 0.5;

struct SyntheticRun {
  std::vector<Eigen::Vector3d> estimate;
  std::vector<Eigen::Vector3d> truth;
  std::vector<FrameStats> stats;
};

// Called before each frame (to change what the matcher will answer) and after it (to inspect the result).
using FrameHook = std::function<void(std::size_t frame, test::KnownCorrespondences& matcher, test::SyntheticFrame& data)>;
using AfterFrame = std::function<void(std::size_t frame, const Tracker& tracker, const FrameResult& result,
                                      const test::KnownCorrespondences& matcher)>;

SyntheticRun run(const std::vector<Eigen::Vector3d>& points, const std::function<CameraPose(double)>& trajectory,
                 std::size_t frames, const TrackerOptions& options, std::uint64_t seed, const FrameHook& before = {},
                 const AfterFrame& after = {}) {
  const io::Calibration calibration = test::freiburg1_calibration();
  const PinholeCamera camera(calibration);
  auto matcher = std::make_unique<test::KnownCorrespondences>();
  test::KnownCorrespondences& correspondences = *matcher;
  Tracker tracker(calibration, options, std::move(matcher));
  const cv::Mat image = test::textured_image(calibration.width, calibration.height);
  std::mt19937_64 random(seed);
  SyntheticRun out;
  for (std::size_t frame = 0; frame < frames; ++frame) {
    const double t = static_cast<double>(frame) / kFrameRate;
    const CameraPose pose = trajectory(t);
    test::SyntheticFrame data = test::observe(points, pose, camera, kPixelNoise, random);
    correspondences.set_frame(data);
    if (before) before(frame, correspondences, data);
    const FrameResult result = tracker.process(image, t, data.detections);
    if (after) after(frame, tracker, result, correspondences);
    out.estimate.push_back(result.position);
    out.truth.push_back(pose.position);
    out.stats.push_back(result.stats);
  }
  return out;
}

std::vector<Eigen::Vector3d> room_points(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  return test::random_points(count, Eigen::Vector3d(-3, -2, 2), Eigen::Vector3d(3, 2, 6), random);
}

double path_length(const std::vector<Eigen::Vector3d>& positions) {
  double length = 0.0;
  for (std::size_t i = 1; i < positions.size(); ++i) length += (positions[i] - positions[i - 1]).norm();
  return length;
}

std::size_t count_lost(const std::vector<FrameStats>& stats) {
  return static_cast<std::size_t>(std::count_if(stats.begin(), stats.end(), [](const FrameStats& s) { return s.lost; }));
}

TEST(SyntheticWorld, TrajectoryAfterSim3AlignmentIsAccurate) {
  const SyntheticRun result = run(room_points(400, 1), test::wobbling_pose, 300, {}, 2);
  const eval::AteResult ate = eval::absolute_trajectory_error(result.estimate, result.truth, eval::Alignment::sim3);
  const double length = path_length(result.truth);
  // The bound: 0.5 px of noise at f = 517 px is 1 mrad, 4 mm at the 4 m mean depth for one point and
  // frame; 25 points averaged per frame and the filter's smoothing leave the drift of the monocular scale
  // (unobservable, only propagated) as the main error, which MonoSLAM-type filters keep to about 1% of the
  // path over a few metres. 1% of this 3.1 m path is 3.1 cm.
  RecordProperty("ate_sim3_rmse_m", std::to_string(ate.statistics.rmse));
  RecordProperty("path_length_m", std::to_string(length));
  EXPECT_LT(ate.statistics.rmse, 0.01 * length) << "path " << length << " m";
  EXPECT_EQ(count_lost(result.stats), 0u);
  std::size_t tracked = 0;
  for (const FrameStats& s : result.stats) tracked += s.inliers() >= 20;
  EXPECT_GT(tracked, 290u);
  std::cout << "ATE Sim(3) rmse " << ate.statistics.rmse << " m over a " << length << " m path, scale "
            << ate.statistics.scale << "\n";
}

TEST(SyntheticWorld, OnePointRansacRejectsInjectedOutliers) {
  // 20% of the observations each frame are moved 5 to 15 px in a random direction (5 to 15 sigma of the
  // filter's 1 px measurement noise, so that none is an inlier in disguise).
  std::mt19937_64 random(9);
  std::set<int> displaced;
  const FrameHook corrupt = [&](std::size_t, test::KnownCorrespondences& matcher, test::SyntheticFrame& data) {
    displaced.clear();
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const auto& [point, pixel] : data.observations) {
      if (unit(random) >= 0.2) continue;
      const double angle = 6.283185307179586 * unit(random);
      const double length = 5.0 + 10.0 * unit(random);
      matcher.displace(point, length * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
      displaced.insert(point);
    }
  };
  std::size_t reached_ransac = 0, accepted = 0, gated = 0, inliers_reaching = 0, inliers_accepted = 0;
  const AfterFrame tally = [&](std::size_t, const Tracker& tracker, const FrameResult&,
                               const test::KnownCorrespondences& matcher) {
    for (const FeatureObservation& o : tracker.last_observations()) {
      const bool reached = o.outcome == MatchOutcome::LowInnovationInlier || o.outcome == MatchOutcome::Rescued ||
                           o.outcome == MatchOutcome::Rejected;
      const bool kept = o.outcome == MatchOutcome::LowInnovationInlier || o.outcome == MatchOutcome::Rescued;
      const bool outlier = o.measured && displaced.count(matcher.point_of(o.id));
      if (outlier) {
        gated += o.outcome == MatchOutcome::OutsideGate;
        reached_ransac += reached;
        accepted += kept;
      } else if (reached) {
        ++inliers_reaching;
        inliers_accepted += kept;
      }
    }
  };
  const SyntheticRun result = run(room_points(400, 1), test::wobbling_pose, 300, {}, 2, corrupt, tally);
  const double rejected_by_ransac = 1.0 - static_cast<double>(accepted) / static_cast<double>(reached_ransac);
  std::cout << "outliers: " << gated << " stopped by the gate, " << reached_ransac << " reached RANSAC, " << accepted
            << " accepted (" << 100.0 * rejected_by_ransac << "% rejected); inliers: " << inliers_accepted << " of "
            << inliers_reaching << " accepted\n";
  EXPECT_GT(reached_ransac, 200u);  // enough to measure a 99% rate
  EXPECT_GE(rejected_by_ransac, 0.99);
  EXPECT_GT(static_cast<double>(inliers_accepted), 0.95 * static_cast<double>(inliers_reaching));
  const eval::AteResult ate = eval::absolute_trajectory_error(result.estimate, result.truth, eval::Alignment::sim3);
  EXPECT_LT(ate.statistics.rmse, 0.01 * path_length(result.truth));
}

// A ring of points 4 to 5.5 m around a camera that walks a 0.5 m circle while turning round once every
// 40 s: features keep leaving the view, and a full turn needs more features than the state may hold.
constexpr double kTwoPi = 6.283185307179586;

std::vector<Eigen::Vector3d> ring_points(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points(count);
  for (Eigen::Vector3d& p : points) {
    const double angle = kTwoPi * unit(random);
    const double radius = 4.0 + 1.5 * unit(random);
    p = {radius * std::sin(angle), -1.5 + 3.0 * unit(random), radius * std::cos(angle)};
  }
  return points;
}

CameraPose turning_pose(double t) {
  const double turn = kTwoPi * t / 40.0;
  const Eigen::Vector3d position(0.5 * std::sin(turn), 0.1 * std::sin(kTwoPi * t / 7.0), 0.5 * std::cos(turn) - 0.5);
  return test::pose_from(position, turn + 0.1 * std::sin(kTwoPi * t / 5.0), 0.1 * std::sin(kTwoPi * t / 9.0));
}

TEST(SyntheticWorld, LongRunStaysFiniteSymmetricPsdAndBounded) {
  constexpr std::size_t kFrames = 3000;  // 100 s, two and a half turns
  TrackerOptions options;
  options.map.max_features = 60;  // well below the ~150 a full turn needs, so eviction runs all along
  std::size_t largest_dimension = 0;
  std::size_t psd_checks = 0;
  const AfterFrame check = [&](std::size_t frame, const Tracker& tracker, const FrameResult& result,
                               const test::KnownCorrespondences&) {
    ASSERT_TRUE(result.position.allFinite() && result.orientation.coeffs().allFinite()) << "frame " << frame;
    const Eigen::MatrixXd& p = tracker.state().covariance();
    ASSERT_TRUE(tracker.state().mean().allFinite() && p.allFinite()) << "frame " << frame;
    largest_dimension = std::max(largest_dimension, static_cast<std::size_t>(tracker.state().dimension()));
    if (frame % 500 != 499) return;
    ++psd_checks;
    EXPECT_TRUE(p == p.transpose()) << "frame " << frame;
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p, Eigen::EigenvaluesOnly).eigenvalues();
    EXPECT_GE(eigenvalues.minCoeff(), -1e-9 * eigenvalues.maxCoeff()) << "frame " << frame;
  };
  const SyntheticRun result = run(ring_points(2500, 4), turning_pose, kFrames, options, 5, {}, check);
  EXPECT_EQ(psd_checks, kFrames / 500);

  std::size_t deleted = 0, most_features = 0;
  for (const FrameStats& s : result.stats) {
    deleted += s.deleted;
    most_features = std::max(most_features, s.features);
  }
  std::cout << "long run: largest state dimension " << largest_dimension << ", most features " << most_features << ", "
            << deleted << " features deleted or evicted, lost frames " << count_lost(result.stats) << "\n";
  EXPECT_EQ(most_features, static_cast<std::size_t>(options.map.max_features));  // the cap was reached...
  EXPECT_LE(largest_dimension, static_cast<std::size_t>(13 + 6 * options.map.max_features));  // ...and held
  EXPECT_GT(deleted, 100u);
  EXPECT_EQ(count_lost(result.stats), 0u);
}

// The first frame with features to add starts from none measured: it adds the target, or the target and
// the surplus. Afterwards the surplus keeps the measured count above the target for longer, so fewer
// frames need detections (the turning camera keeps losing features), and no frame is lost.
TEST(SyntheticWorld, InitialisationSurplusAddsMoreFeaturesPerDetection) {
  constexpr std::size_t kFrames = 300;
  const auto points = ring_points(2500, 4);
  const auto frames_adding = [](const SyntheticRun& run) {
    return std::count_if(run.stats.begin(), run.stats.end(), [](const FrameStats& s) { return s.added > 0; });
  };
  const SyntheticRun reference = run(points, turning_pose, kFrames, {}, 5);
  TrackerOptions options;
  options.map.initialisation_surplus = 10;
  const SyntheticRun surplus = run(points, turning_pose, kFrames, options, 5);

  EXPECT_EQ(reference.stats[1].added, 25u);
  EXPECT_EQ(surplus.stats[1].added, 35u);
  EXPECT_LT(frames_adding(surplus), frames_adding(reference));
  EXPECT_EQ(count_lost(surplus.stats), 0u);
  std::cout << "frames adding features: " << frames_adding(reference) << " without a surplus, "
            << frames_adding(surplus) << " with 10\n";
}

}  // namespace
}  // namespace kazeslam::slam
