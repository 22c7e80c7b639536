// Alignment, ATE and RPE on hand-computed cases and on the fr1_xyz ground truth.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "kazeslam/eval/ate.hpp"
#include "support/exception_message.hpp"
#include "support/test_data.hpp"

namespace kazeslam::eval {
namespace {

using Points = std::vector<Eigen::Vector3d>;

Eigen::Matrix3d rotation_about(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

std::string error_of(const Points& estimate, const Points& ground_truth) {
  return test::message_of<std::invalid_argument>([&] { align(estimate, ground_truth, Alignment::se3); });
}

// A tetrahedron-like set, not coplanar.
const Points kFourPoints = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};

TEST(Ate, ConstantOffsetIsExactBeforeAlignmentAndZeroAfter) {
  const Eigen::Vector3d offset(0.3, -0.2, 0.6);  // |offset| = 0.7
  Points estimate;
  for (const Eigen::Vector3d& p : kFourPoints) estimate.push_back(p + offset);

  const ErrorStatistics before = summarise_errors(position_errors(estimate, kFourPoints, SimilarityTransform{}));
  EXPECT_NEAR(before.rmse, 0.7, 1e-15);
  EXPECT_NEAR(before.mean, 0.7, 1e-15);
  EXPECT_NEAR(before.std, 0.0, 1e-15);

  for (const Alignment kind : {Alignment::se3, Alignment::sim3}) {
    const AteResult after = absolute_trajectory_error(estimate, kFourPoints, kind);
    EXPECT_EQ(after.statistics.pairs, 4u);
    EXPECT_LT(after.statistics.max, 1e-14);
    EXPECT_NEAR(after.statistics.scale, 1.0, 1e-14);
    EXPECT_TRUE(after.alignment.translation.isApprox(-offset, 1e-14));
    EXPECT_TRUE(after.alignment.rotation.isIdentity(1e-14));
  }
}

TEST(Ate, StatisticsOfAKnownErrorPattern) {
  // Errors 2 4 4 4 5 5 7 9 along varied directions: mean 5, population std 2, median 4.5, rmse sqrt(29).
  const std::vector<double> lengths = {4, 2, 9, 4, 5, 7, 4, 5};
  Points ground_truth, estimate;
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    const double angle = static_cast<double>(k);
    ground_truth.emplace_back(angle, 2 * angle, -angle);
    estimate.push_back(ground_truth.back() + lengths[k] * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0));
  }
  const ErrorStatistics s = summarise_errors(position_errors(estimate, ground_truth, SimilarityTransform{}));
  EXPECT_NEAR(s.rmse, std::sqrt(29.0), 1e-14);
  EXPECT_NEAR(s.mean, 5.0, 1e-14);
  EXPECT_NEAR(s.median, 4.5, 1e-14);
  EXPECT_NEAR(s.std, 2.0, 1e-14);
  EXPECT_NEAR(s.min, 2.0, 1e-14);
  EXPECT_NEAR(s.max, 9.0, 1e-14);
  EXPECT_EQ(summarise_errors({3.0, 1.0, 2.0}).median, 2.0);  // odd count: the middle value
  EXPECT_THROW(summarise_errors({}), std::invalid_argument);
}

TEST(Ate, ErrorsNoRigidMotionCanRemoveSurviveAlignment) {
  // A saddle: the corners of a square pushed alternately up and down by d. The cross-covariance has no
  // term that couples z, so the best rotation is the identity and every error stays d.
  const double d = 0.05;
  const Points ground_truth = {{1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
  const Points estimate = {{1, 1, d}, {-1, -1, d}, {1, -1, -d}, {-1, 1, -d}};
  const AteResult se3 = absolute_trajectory_error(estimate, ground_truth, Alignment::se3);
  EXPECT_NEAR(se3.statistics.rmse, d, 1e-15);
  EXPECT_NEAR(se3.statistics.min, d, 1e-15);
  EXPECT_NEAR(se3.statistics.max, d, 1e-15);
  EXPECT_NEAR(se3.statistics.std, 0.0, 1e-15);
  EXPECT_TRUE(se3.alignment.rotation.isIdentity(1e-14));
}

TEST(Alignment, PlanarPointsGiveAProperRotation) {
  // Coplanar points leave the third singular value zero, where the SVD may pair up axes as a reflection.
  const Eigen::Matrix3d turn = rotation_about({0.2, -1, 0.4}, 2.5);
  const Points ground_truth = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {1, 0.5, 0}};
  Points estimate;
  for (const Eigen::Vector3d& p : ground_truth) estimate.push_back(turn * p);
  const SimilarityTransform fit = align(estimate, ground_truth, Alignment::se3);
  EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-14);
  EXPECT_TRUE(fit.rotation.isApprox(turn.transpose(), 1e-14));
  EXPECT_LT(summarise_errors(position_errors(estimate, ground_truth, fit)).max, 1e-14);
}

TEST(Alignment, AMirroredEstimateGetsARotationNotAReflection) {
  Points estimate;
  for (const Eigen::Vector3d& p : kFourPoints) estimate.emplace_back(-p.x(), p.y(), p.z());
  for (const Alignment kind : {Alignment::se3, Alignment::sim3}) {
    const AteResult fit = absolute_trajectory_error(estimate, kFourPoints, kind);
    EXPECT_NEAR(fit.alignment.rotation.determinant(), 1.0, 1e-14);
    EXPECT_TRUE((fit.alignment.rotation.transpose() * fit.alignment.rotation).isIdentity(1e-14));
    EXPECT_GT(fit.statistics.rmse, 0.1);  // a reflection would have fitted exactly
    EXPECT_GT(fit.alignment.scale, 0.0);
  }
}

TEST(Alignment, RejectsTooFewIdenticalOrCollinearPoints) {
  EXPECT_NE(error_of({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}).find("at least 3 position pairs, got 2"),
            std::string::npos);
  EXPECT_NE(error_of(Points(5, {0.1, 0.2, 0.3}), kFourPoints).find("5 estimated positions but 4 ground-truth"),
            std::string::npos);
  EXPECT_NE(error_of(Points(4, {0.1, 0.2, 0.3}), kFourPoints).find("all the same point"), std::string::npos);
  EXPECT_NE(error_of(kFourPoints, Points(4, {0.1, 0.2, 0.3})).find("all the same point"), std::string::npos);
  Points line;
  for (int k = 0; k < 4; ++k) line.push_back(Eigen::Vector3d(0.1, 0.2, 0.3) + 0.7 * k * Eigen::Vector3d(1, -2, 0.5));
  EXPECT_NE(error_of(line, kFourPoints).find("lie on one line"), std::string::npos);
  EXPECT_NE(error_of(kFourPoints, line).find("lie on one line"), std::string::npos);
}

// An estimate that is the ground truth turned and scaled by 1e-200 or 1e160 (metres squared under- or
// overflow a double there) is still fitted exactly; a scale beyond a double's range is an error, not NaN.
TEST(Alignment, ExtremeScalesAreFittedOrRefused) {
  const Eigen::Matrix3d turn = rotation_about({1, 2, -0.5}, 0.7);
  for (const double factor : {1e-200, 1e160}) {
    Points estimate;
    for (const Eigen::Vector3d& p : kFourPoints) estimate.push_back(factor * (turn * p));
    const AteResult fit = absolute_trajectory_error(estimate, kFourPoints, Alignment::sim3);
    EXPECT_NEAR(fit.alignment.scale * factor, 1.0, 1e-12) << factor;
    EXPECT_TRUE(fit.alignment.rotation.isApprox(turn.transpose(), 1e-12)) << factor;
    EXPECT_LT(fit.statistics.rmse, 1e-12) << factor;
  }
  Points tiny, huge;
  for (const Eigen::Vector3d& p : kFourPoints) {
    tiny.push_back(1e-200 * p);
    huge.push_back(1e200 * p);
  }
  const std::string message =
      test::message_of<std::invalid_argument>([&] { align(tiny, huge, Alignment::sim3); });
  EXPECT_NE(message.find("not representable (extents 2.25e-200 and 2.25e+200)"), std::string::npos) << message;
}

// fr1_xyz, or an empty trajectory when the shared data is absent (the caller skips).
Trajectory load_fr1_xyz(std::filesystem::path& path) {
  path = test::shared_dir() / "data/tum/groundtruth/fr1_xyz.txt";
  return std::filesystem::exists(path) ? read_tum_trajectory(path) : Trajectory{};
}

TEST(Ate, RecoversAKnownSimilarityOnRealGroundTruth) {
  std::filesystem::path path;
  const Trajectory ground_truth = load_fr1_xyz(path);
  KAZESLAM_SKIP_IF_MISSING(ground_truth, path);

  // estimate = T^-1(ground truth), so that aligning the estimate onto the ground truth must give T.
  const Eigen::Matrix3d rotation = rotation_about({0.3, -0.5, 0.8}, 1.9);
  const Eigen::Vector3d translation(2.5, -1.25, 0.75);
  const double scale = 0.37;
  Trajectory estimate = ground_truth;
  for (StampedPose& pose : estimate) {
    pose.position = rotation.transpose() * (pose.position - translation) / scale;
    pose.orientation = Eigen::Quaterniond(rotation.transpose()) * pose.orientation;
  }

  const Evaluation result = evaluate(ground_truth, estimate);
  EXPECT_EQ(result.pairs.size(), ground_truth.size());
  const SimilarityTransform& fit = result.sim3.alignment;
  EXPECT_LT((fit.rotation - rotation).norm(), 1e-9);
  EXPECT_LT((fit.translation - translation).norm(), 1e-9);
  EXPECT_NEAR(fit.scale, scale, 1e-9);
  EXPECT_NEAR(result.sim3.statistics.scale, scale, 1e-9);
  EXPECT_LT(result.sim3.statistics.rmse, 1e-9);
  EXPECT_LT(result.sim3.statistics.max, 1e-9);
  // Without scale the shrunken estimate cannot fit.
  EXPECT_EQ(result.se3.statistics.scale, 1.0);
  EXPECT_GT(result.se3.statistics.rmse, 0.01);

  ASSERT_TRUE(result.rpe.has_value());
  EXPECT_GT(result.rpe->translation.rmse, 0.01);  // unscaled motion of the estimate
  EXPECT_LT(result.rpe->rotation_deg.max, 1e-6);

  EvaluationOptions scaled;
  scaled.rpe_with_sim3_scale = true;
  const Evaluation rescaled = evaluate(ground_truth, estimate, scaled);
  ASSERT_TRUE(rescaled.rpe.has_value());
  EXPECT_LT(rescaled.rpe->translation.max, 1e-9);
}

TEST(Evaluate, AppliesTheAssociationOptions) {
  std::filesystem::path path;
  const Trajectory ground_truth = load_fr1_xyz(path);
  KAZESLAM_SKIP_IF_MISSING(ground_truth, path);
  Trajectory delayed = ground_truth;
  for (StampedPose& pose : delayed) pose.stamp -= 5.0;

  // Without the offset the stamps still pair up, with poses 5 s apart.
  EXPECT_GT(evaluate(ground_truth, delayed).se3.statistics.rmse, 0.01);
  EvaluationOptions options;
  options.association.offset = 5.0;
  const Evaluation result = evaluate(ground_truth, delayed, options);
  EXPECT_EQ(result.pairs.size(), ground_truth.size());
  EXPECT_LT(result.se3.statistics.rmse, 1e-12);
}

TEST(Evaluate, ExplainsEmptyAndDisjointTrajectories) {
  const Trajectory some = {{1.0, {0, 0, 0}, {1, 0, 0, 0}}, {2.0, {1, 0, 0}, {1, 0, 0, 0}}};
  const Trajectory later = {{10.0, {0, 0, 0}, {1, 0, 0, 0}}};
  EXPECT_THROW(evaluate({}, some), std::invalid_argument);
  EXPECT_THROW(evaluate(some, {}), std::invalid_argument);
  try {
    evaluate(some, later);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "no associated poses within 0.02 s (offset 0 s): ground truth has 2 poses, stamps 1.000000 to "
              "2.000000, estimate has 1 poses, stamps 10.000000 to 10.000000");
  }
}

// Poses every 0.1 s for 5 s: the ground truth flies along its rotated x axis at 1 m/s while turning
// about z at 5 deg/s; `speed` and `turn_rate` set the estimate's.
struct Flight {
  Trajectory ground_truth;
  Trajectory estimate;
};

Flight fly(double speed, double turn_rate_deg) {
  const Eigen::Quaterniond mounting(rotation_about({1, 1, 0}, 0.4));
  Flight flight;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 * k;
    const auto pose = [&](double v, double rate_deg) {
      const double heading_angle = rate_deg * t * std::numbers::pi / 180;
      const Eigen::Quaterniond heading(Eigen::AngleAxisd(heading_angle, Eigen::Vector3d::UnitZ()));
      return StampedPose{t, mounting * Eigen::Vector3d(v * t, 0, 0), mounting * heading};
    };
    flight.ground_truth.push_back(pose(1.0, 5.0));
    flight.estimate.push_back(pose(speed, 5.0 + turn_rate_deg));
  }
  return flight;
}

TEST(Rpe, PerfectEstimateHasNoError) {
  const Flight flight = fly(1.0, 0.0);
  const auto rpe = relative_pose_error(flight.ground_truth, flight.estimate, {});
  ASSERT_TRUE(rpe.has_value());
  // Poses 0..38 pair with 10..48; from 39 on the closest pose to t + 1 s is the last one.
  EXPECT_EQ(rpe->pairs, 39u);
  EXPECT_LT(rpe->translation.max, 1e-14);
  EXPECT_LT(rpe->rotation_deg.max, 1e-12);
}

TEST(Rpe, ConstantVelocityDriftGivesItsPerSecondError) {
  // 10% too fast, on a straight line in world coordinates: 0.1 m per second in every pair.
  const Flight flight = fly(1.1, 0.0);
  const auto rpe = relative_pose_error(flight.ground_truth, flight.estimate, {});
  ASSERT_TRUE(rpe.has_value());
  EXPECT_NEAR(rpe->translation.rmse, 0.1, 1e-12);
  EXPECT_NEAR(rpe->translation.min, 0.1, 1e-12);
  EXPECT_NEAR(rpe->translation.max, 0.1, 1e-12);
  EXPECT_NEAR(rpe->translation.std, 0.0, 1e-12);
  EXPECT_LT(rpe->rotation_deg.max, 1e-12);

  // The Sim(3) scale of a monocular run removes it.
  const auto scaled = relative_pose_error(flight.ground_truth, flight.estimate, {.estimate_scale = 1.0 / 1.1});
  EXPECT_LT(scaled->translation.max, 1e-14);
}

TEST(Rpe, ConstantTurnRateDriftGivesItsPerSecondError) {
  // Turning 2 deg/s too fast: 2 deg per second of rotation error; the positions are exact.
  const Flight flight = fly(1.0, 2.0);
  const auto rpe = relative_pose_error(flight.ground_truth, flight.estimate, {});
  ASSERT_TRUE(rpe.has_value());
  EXPECT_NEAR(rpe->rotation_deg.mean, 2.0, 1e-10);
  EXPECT_NEAR(rpe->rotation_deg.min, 2.0, 1e-10);
  EXPECT_NEAR(rpe->rotation_deg.max, 2.0, 1e-10);
  // E = B A^-1 (evaluate_rpe.py's order): its translation is the estimated 1 m motion minus the true one
  // turned by the rotation error, two unit vectors whose headings differ by the 2 deg/s * t_k the estimate
  // has drifted by pose k plus the 2 deg it turns too far within the pair: 2 sin(angle / 2) per metre.
  const double first_angle = 2.0 * std::numbers::pi / 180, last_angle = (2.0 + 2.0 * 3.8) * std::numbers::pi / 180;
  EXPECT_NEAR(rpe->translation.min, 2 * std::sin(first_angle / 2), 1e-12);
  EXPECT_NEAR(rpe->translation.max, 2 * std::sin(last_angle / 2), 1e-12);
}

TEST(Rpe, ShortTrajectoriesAndBadInput) {
  const Flight flight = fly(1.0, 0.0);
  const Trajectory half_second(flight.ground_truth.begin(), flight.ground_truth.begin() + 5);
  EXPECT_FALSE(relative_pose_error(half_second, half_second, {}).has_value());
  EXPECT_THROW(relative_pose_error(half_second, flight.estimate, {}), std::invalid_argument);
  EXPECT_THROW(relative_pose_error(half_second, half_second, {.delta = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace kazeslam::eval
