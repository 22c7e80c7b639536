// The state container and the update algebra: the feature index through insertions, deletions and
// conversions; conversion by linearity index keeps the point; the sparse EKF update equals the dense
// textbook one; covariance checks and repair; the RANSAC hypothesis count.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Eigenvalues>
#include <tbb/task_arena.h>

#include "kazeslam/slam/feature_init.hpp"
#include "kazeslam/slam/map_management.hpp"
#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/ransac.hpp"
#include "synthetic_world.hpp"

namespace kazeslam::slam {
namespace {

namespace cb = camera_block;

Eigen::MatrixXd random_spd(Eigen::Index n, double scale, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(random);
  Eigen::MatrixXd spd = scale * (a * a.transpose() / static_cast<double>(n));
  spd.diagonal().array() += 1e-3 * scale;
  mirror_lower_triangle(spd);  // the product rounds differently on the two sides
  return spd;
}

// A camera at the origin looking along +z and `count` inverse-depth features in front of it.
FilterState state_with_features(int count, const PinholeCamera& camera) {
  FilterState state;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d pixel(100.0 + 90.0 * (i % 5), 80.0 + 70.0 * (i / 5));
    add_inverse_depth_feature(state, pixel, camera, {0.5, 0.2}, 1.0, 0);
  }
  return state;
}

// Adding several features at once is adding them one after another, bit for bit (the later ones'
// covariance includes the earlier ones), with an id per pixel and nothing for a pixel beyond the image's
// undistortable range.
TEST(FeatureIndex, BatchInsertionEqualsOneAtATime) {
  const PinholeCamera camera(test::freiburg1_calibration());
  FilterState one_at_a_time = state_with_features(3, camera);
  one_at_a_time.covariance() = random_spd(one_at_a_time.dimension(), 0.01, 2);
  FilterState batch = one_at_a_time;
  const std::vector<Eigen::Vector2d> pixels = {{50, 60}, {1e7, 1e7}, {600, 400}, {320, 240}};
  std::vector<std::optional<FeatureId>> expected;
  for (const Eigen::Vector2d& pixel : pixels) {
    expected.push_back(add_inverse_depth_feature(one_at_a_time, pixel, camera, {0.5, 0.2}, 1.0, 7));
  }
  const std::vector<std::optional<FeatureId>> ids = add_inverse_depth_features(batch, pixels, camera, {0.5, 0.2}, 1.0, 7);
  EXPECT_FALSE(ids[1]);
  EXPECT_EQ(ids, (std::vector<std::optional<FeatureId>>{4, std::nullopt, 5, 6}));
  EXPECT_EQ(batch.mean(), one_at_a_time.mean());
  EXPECT_EQ(batch.covariance(), one_at_a_time.covariance());
  EXPECT_THROW(batch.add_feature(FeatureKind::Xyz, Eigen::Vector3d::Zero(), Eigen::MatrixXd::Zero(3, 5),
                                 Eigen::Matrix3d::Identity(), 0),
               std::invalid_argument);
  EXPECT_EQ(batch.covariance(), one_at_a_time.covariance());  // a refused feature leaves the state as it was
  EXPECT_EQ(batch.feature_count(), one_at_a_time.feature_count());
}

TEST(FeatureIndex, IdsSurviveDeletionAndConversion) {
  const PinholeCamera camera(test::freiburg1_calibration());
  FilterState state = state_with_features(6, camera);
  state.covariance() = random_spd(state.dimension(), 0.01, 1);
  const Eigen::MatrixXd before = state.covariance();
  const Eigen::VectorXd mean_before = state.mean();
  std::vector<FeatureId> ids;
  for (const FeatureSlot& slot : state.features()) ids.push_back(slot.id);
  ASSERT_EQ(ids, (std::vector<FeatureId>{1, 2, 3, 4, 5, 6}));

  const std::vector<FeatureId> doomed = {2, 5, 42};
  state.remove_features(doomed);
  EXPECT_EQ(state.feature_count(), 4u);
  EXPECT_EQ(state.dimension(), cb::size + 4 * 6);
  EXPECT_EQ(state.find(2), nullptr);
  EXPECT_EQ(state.find(5), nullptr);
  // The kept rows and columns are the old ones, in order.
  std::vector<Eigen::Index> kept(cb::size);
  for (Eigen::Index i = 0; i < cb::size; ++i) kept[i] = i;
  for (const FeatureId id : {1, 3, 4, 6}) {
    const Eigen::Index old_offset = cb::size + 6 * static_cast<Eigen::Index>(id - 1);
    for (Eigen::Index i = 0; i < 6; ++i) kept.push_back(old_offset + i);
    ASSERT_NE(state.find(id), nullptr);
    EXPECT_EQ(state.mean().segment<6>(state.find(id)->offset), mean_before.segment<6>(old_offset));
  }
  EXPECT_TRUE(state.covariance() == Eigen::MatrixXd(before(kept, kept)));

  // A conversion shrinks one feature; the ones after it move, and ids still find them.
  const Eigen::VectorXd six_before = state.feature_parameters(*state.find(6));
  convert_to_xyz(state, 3);
  EXPECT_EQ(state.find(3)->kind, FeatureKind::Xyz);
  EXPECT_EQ(state.dimension(), cb::size + 3 * 6 + 3);
  EXPECT_EQ(state.find(6)->offset, cb::size + 6 + 3 + 6);
  EXPECT_EQ(state.feature_parameters(*state.find(6)), six_before);

  // New ids are never reused.
  EXPECT_EQ(*add_inverse_depth_feature(state, {320, 240}, camera, {}, 1.0, 0), 7u);
  state.remove_all_features();
  EXPECT_EQ(state.dimension(), cb::size);
  EXPECT_EQ(*add_inverse_depth_feature(state, {320, 240}, camera, {}, 1.0, 0), 8u);
}

// The state edits its covariance in place, within storage that grows as features are added. Against the
// textbook operations on a dense copy: deletion is P(kept, kept) and conversion J P J^T with J the identity
// except for the feature's block, through growth, deletions at the front, middle and end, and conversions.
TEST(FeatureIndex, InPlaceEditsEqualTheDenseOperations) {
  const PinholeCamera camera(test::freiburg1_calibration());
  FilterState state = state_with_features(12, camera);
  state.covariance() = random_spd(state.dimension(), 0.01, 9);
  Eigen::MatrixXd dense = state.covariance();
  Eigen::VectorXd dense_mean = state.mean();

  const auto remove = [&](std::vector<FeatureId> ids) {
    std::vector<Eigen::Index> kept;
    for (Eigen::Index i = 0; i < cb::size; ++i) kept.push_back(i);
    for (const FeatureSlot& slot : state.features()) {
      if (std::find(ids.begin(), ids.end(), slot.id) != ids.end()) continue;
      for (Eigen::Index i = 0; i < slot.size(); ++i) kept.push_back(slot.offset + i);
    }
    state.remove_features(ids);
    dense = Eigen::MatrixXd(dense(kept, kept));
    dense_mean = Eigen::VectorXd(dense_mean(kept));
    ASSERT_TRUE(state.covariance() == dense);
    ASSERT_TRUE(state.mean() == dense_mean);
  };
  const auto convert = [&](FeatureId id) {
    const FeatureSlot slot = *state.find(id);
    Eigen::Matrix<double, 3, 6> feature_jacobian;
    inverse_depth_point(state.mean().segment<6>(slot.offset), &feature_jacobian);
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(state.dimension() - 3, state.dimension());
    j.topLeftCorner(slot.offset, slot.offset).setIdentity();
    j.block<3, 6>(slot.offset, slot.offset) = feature_jacobian;
    const Eigen::Index after = state.dimension() - slot.offset - 6;
    j.bottomRightCorner(after, after).setIdentity();
    convert_to_xyz(state, id);
    dense = j * dense * j.transpose();
    ASSERT_LT((state.covariance() - dense).cwiseAbs().maxCoeff(), 1e-15);
    ASSERT_TRUE(state.covariance() == state.covariance().transpose());
    dense = state.covariance();
    dense_mean = state.mean();
  };

  remove({1});          // the first feature: every other entry moves
  remove({4, 7, 12});   // the middle and the last
  convert(5);
  convert(2);           // a feature before an already converted one
  remove({5});          // a converted one
  // Growth past the storage keeps every entry.
  const std::optional<FeatureId> added = add_inverse_depth_feature(state, {320, 240}, camera, {0.5, 0.2}, 1.0, 0);
  ASSERT_TRUE(added);
  for (int i = 0; i < 20; ++i) add_inverse_depth_feature(state, {100.0 + 20 * i, 200}, camera, {0.5, 0.2}, 1.0, 0);
  EXPECT_TRUE(state.covariance().topLeftCorner(dense.rows(), dense.cols()) == dense);
  dense = state.covariance();
  dense_mean = state.mean();
  remove({*added, 3});  // in storage grown beyond the state
  EXPECT_THROW(state.reparametrise_feature(2, FeatureKind::InverseDepth, Eigen::VectorXd::Zero(6),
                                           Eigen::MatrixXd::Zero(6, 3)),
               std::invalid_argument);
}

TEST(Conversion, KeepsThePointTheProjectionAndItsUncertainty) {
  const PinholeCamera camera(test::freiburg1_calibration());
  FilterState state = state_with_features(3, camera);
  state.covariance() = random_spd(state.dimension(), 1e-4, 2);
  // Move the camera so that the prediction involves parallax.
  state.mean().segment<3>(cb::position) << 0.2, -0.1, 0.05;
  const FeatureSlot slot = state.features()[1];
  const Eigen::Vector3d expected_point = inverse_depth_point(state.mean().segment<6>(slot.offset));
  const MeasurementPrediction before = *predict_measurement(state, slot, camera, 1.0);
  convert_to_xyz(state, slot.id);
  const FeatureSlot& converted = *state.find(slot.id);
  EXPECT_LT((state.mean().segment<3>(converted.offset) - expected_point).norm(), 1e-12);
  const MeasurementPrediction after = *predict_measurement(state, converted, camera, 1.0);
  EXPECT_LT((after.pixel - before.pixel).norm(), 1e-9);
  // h_inverse_depth = h_xyz o point, so H_xyz J = H_inverse_depth and S does not change.
  EXPECT_LT((after.innovation_covariance - before.innovation_covariance).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_TRUE(check_covariance(state.covariance(), true).ok());
}

TEST(Conversion, LinearityIndexFollowsItsDefinition) {
  FilterState state;
  InverseDepthVector feature;
  feature << 0, 0, 0, 0, 0, 0.5;  // 2 units straight ahead of the anchor
  state.add_feature(FeatureKind::InverseDepth, feature, Eigen::MatrixXd::Zero(6, cb::size),
                    Eigen::MatrixXd::Identity(6, 6) * 1e-4, 0);
  // Seen from the anchor: cos(alpha) = 1, d = 2, sigma_d = 0.01 / 0.25 = 0.04, L = 4 * 0.04 / 2 = 0.08.
  EXPECT_NEAR(linearity_index(state, state.features()[0]), 0.08, 1e-12);
  EXPECT_EQ(features_to_convert(state, MapOptions{}), std::vector<FeatureId>{1});
  // Seen from the side at the same distance: d = |(-1.6, 0, 1.2)| = 2, cos(alpha) = 0.6, L = 0.048.
  state.mean().segment<3>(cb::position) << 1.6, 0.0, 0.8;
  EXPECT_NEAR(linearity_index(state, state.features()[0]), 4 * 0.04 * 0.6 / 2.0, 1e-12);
  state.covariance()(cb::size + 5, cb::size + 5) = 0.04;  // sigma_rho 0.2: sigma_d 0.8, L = 0.96
  EXPECT_TRUE(features_to_convert(state, MapOptions{}).empty());
}

TEST(EkfUpdate, SparseUpdateEqualsDenseTextbookUpdate) {
  const PinholeCamera camera(test::freiburg1_calibration());
  FilterState state = state_with_features(5, camera);
  convert_to_xyz(state, 2);
  state.covariance() = random_spd(state.dimension(), 1e-4, 3);
  state.mean().segment<3>(cb::position) << 0.05, 0.02, -0.03;
  std::vector<Match> matches;
  for (const FeatureId id : {1, 2, 4}) {
    const MeasurementPrediction prediction = *predict_measurement(state, *state.find(id), camera, 1.0);
    matches.push_back({prediction, prediction.pixel + Eigen::Vector2d(0.7, -0.4) * static_cast<double>(id)});
  }
  const Eigen::Index n = state.dimension();
  const Eigen::Index rows = 2 * static_cast<Eigen::Index>(matches.size());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(rows, n);
  Eigen::VectorXd nu(rows);
  for (std::size_t j = 0; j < matches.size(); ++j) {
    const auto& p = matches[j].prediction;
    const Eigen::Index row = 2 * static_cast<Eigen::Index>(j);
    h.block(row, 0, 2, cb::pose_size) = p.camera_jacobian;
    h.block(row, p.feature_offset, 2, p.feature_size) = p.feature_jacobian.leftCols(p.feature_size);
    nu.segment<2>(row) = matches[j].innovation();
  }
  const Eigen::MatrixXd& p = state.covariance();
  const Eigen::MatrixXd s = h * p * h.transpose() + Eigen::MatrixXd::Identity(rows, rows);
  const Eigen::MatrixXd k = p * h.transpose() * s.inverse();
  Eigen::VectorXd expected_mean = state.mean() + k * nu;
  Eigen::MatrixXd expected_p = p - k * s * k.transpose();
  // Then the quaternion normalisation, densely.
  Eigen::MatrixXd j = Eigen::MatrixXd::Identity(n, n);
  j.block<4, 4>(cb::orientation, cb::orientation) = normalisation_jacobian(expected_mean.segment<4>(cb::orientation));
  expected_p = j * expected_p * j.transpose();
  expected_mean.segment<4>(cb::orientation).normalize();

  ASSERT_TRUE(ekf_update(state, matches, 1.0));
  EXPECT_LT((state.mean() - expected_mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((state.covariance() - expected_p).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(state.covariance() == state.covariance().transpose());
  EXPECT_NEAR(state.orientation().norm(), 1.0, 1e-15);
}

// The covariance update runs its column blocks in parallel: bit for bit the same in arenas of 1, 2 and 3
// threads, on a state of 25 features (163 parameters, 11 blocks) measured through 13 of them.
TEST(EkfUpdate, SameResultWhateverTheThreadCount) {
  const PinholeCamera camera(test::freiburg1_calibration());
  FilterState initial = state_with_features(25, camera);
  initial.covariance() = random_spd(initial.dimension(), 1e-4, 5);
  std::vector<Match> matches;
  for (FeatureId id = 1; id <= 25; id += 2) {
    const MeasurementPrediction prediction = *predict_measurement(initial, *initial.find(id), camera, 1.0);
    matches.push_back({prediction, prediction.pixel + Eigen::Vector2d(0.3, -0.2)});
  }
  const auto updated_in_arena = [&](int threads) {
    FilterState state = initial;
    tbb::task_arena arena(threads);
    arena.execute([&] { EXPECT_TRUE(ekf_update(state, matches, 1.0)); });
    return state;
  };
  const FilterState one = updated_in_arena(1);
  EXPECT_NE(one.covariance(), initial.covariance());
  for (const int threads : {2, 3}) {
    const FilterState other = updated_in_arena(threads);
    EXPECT_TRUE(other.mean() == one.mean()) << threads << " threads";
    EXPECT_TRUE(other.covariance() == one.covariance()) << threads << " threads";
  }
}

TEST(EkfUpdate, RefusesAnIndefiniteInnovationCovariance) {
  const PinholeCamera camera(test::freiburg1_calibration());
  FilterState state = state_with_features(2, camera);
  const MeasurementPrediction prediction = *predict_measurement(state, state.features()[0], camera, 1.0);
  const Eigen::VectorXd mean = state.mean();
  const Match match{prediction, prediction.pixel + Eigen::Vector2d(1, 1)};
  EXPECT_FALSE(ekf_update(state, std::span(&match, 1), -5.0));  // R = -5 I: S not PD
  EXPECT_EQ(state.mean(), mean);
}

TEST(Gate, EllipseOfAKnownCovariance) {
  // S with eigenvalues 9 and 1, the larger along (1, 1) / sqrt(2).
  const Eigen::Matrix2d s = (Eigen::Matrix2d() << 5, 4, 4, 5).finished();
  const GateEllipse gate = gate_ellipse(Eigen::Vector2d(10, 20), s);
  EXPECT_NEAR(gate.semi_axes[0], std::sqrt(kChiSquare95TwoDof * 9.0), 1e-12);
  EXPECT_NEAR(gate.semi_axes[1], std::sqrt(kChiSquare95TwoDof * 1.0), 1e-12);
  EXPECT_NEAR(std::abs(std::tan(gate.angle)), 1.0, 1e-12);
  EXPECT_NEAR(gate.half_extent.x(), std::sqrt(kChiSquare95TwoDof * 5.0), 1e-12);
  // A point on the ellipse's boundary along the major axis sits at chi2 exactly.
  const Eigen::Vector2d boundary = gate.semi_axes[0] * Eigen::Vector2d(std::cos(gate.angle), std::sin(gate.angle));
  EXPECT_NEAR(squared_mahalanobis(s, boundary), kChiSquare95TwoDof, 1e-12);
  EXPECT_TRUE(std::isinf(squared_mahalanobis(-s, boundary)));
}

TEST(CovarianceHealth, DetectsAndRepairsNonPsdMatrices) {
  Eigen::MatrixXd p = random_spd(20, 1.0, 4);
  EXPECT_TRUE(check_covariance(p, true).ok());
  // Singular PSD (a zero gauge block) is healthy.
  p.row(0).setZero();
  p.col(0).setZero();
  EXPECT_TRUE(check_covariance(p, true).ok());
  // One negative eigenvalue: the full check finds it, the repair clips it to zero and changes the rest little.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(p);
  Eigen::VectorXd eigenvalues = solver.eigenvalues();
  eigenvalues[5] = -0.05;
  Eigen::MatrixXd broken = solver.eigenvectors() * eigenvalues.asDiagonal() * solver.eigenvectors().transpose();
  mirror_lower_triangle(broken);
  EXPECT_FALSE(check_covariance(broken, true).positive_semidefinite);
  const Eigen::MatrixXd original = broken;
  ASSERT_TRUE(repair_covariance(broken));
  EXPECT_TRUE(check_covariance(broken, true).ok());
  EXPECT_NEAR((broken - original).norm(), 0.05, 1e-9);  // the Frobenius distance of the nearest PSD matrix
  // A non-finite entry: the cheap check reads the lower triangle, the full one the whole matrix.
  Eigen::MatrixXd upper_nan = broken;
  upper_nan(3, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(check_covariance(upper_nan, false).finite);
  EXPECT_FALSE(check_covariance(upper_nan, true).finite);
  broken(4, 3) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(check_covariance(broken, false).finite);
  EXPECT_FALSE(repair_covariance(broken));
}

TEST(Ransac, HypothesisCountFollowsTheFormula) {
  EXPECT_EQ(hypotheses_needed(0.5, 0.99, 1000), 7u);   // log(0.01) / log(0.5) = 6.64
  EXPECT_EQ(hypotheses_needed(0.8, 0.99, 1000), 3u);   // 4.61 / 1.61 = 2.86
  EXPECT_EQ(hypotheses_needed(0.1, 0.99, 1000), 44u);  // 4.6 / 0.105 = 43.7
  EXPECT_EQ(hypotheses_needed(1.0, 0.99, 1000), 1u);
  EXPECT_EQ(hypotheses_needed(0.0, 0.99, 1000), 1000u);
  EXPECT_EQ(hypotheses_needed(0.001, 0.99, 1000), 1000u);
}

}  // namespace
}  // namespace kazeslam::slam
