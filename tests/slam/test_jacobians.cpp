// Every analytic Jacobian of the filter against central differences: quaternion algebra, inverse-depth
// parametrisation, constant-velocity prediction and its process noise, measurements of inverse-depth and
// XYZ features, and feature initialisation with its covariance augmentation.
#include <gtest/gtest.h>

#include <random>

#include "kazeslam/slam/feature_init.hpp"
#include "kazeslam/slam/inverse_depth.hpp"
#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/propagation.hpp"
#include "kazeslam/slam/quaternion.hpp"
#include "numeric_jacobian.hpp"
#include "synthetic_world.hpp"

namespace kazeslam::slam {
namespace {

namespace cb = camera_block;
using test::numeric_jacobian;
using test::relative_difference;

constexpr double kTolerance = 1e-7;

Quaternion random_unit_quaternion(std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  return Quaternion(normal(random), normal(random), normal(random), normal(random)).normalized();
}

// A camera somewhere, turning and moving, in the state layout.
CameraVector moving_camera() {
  CameraVector camera;
  const Quaternion q = from_eigen(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, 0.1).normalized())));
  camera << 0.3, -0.2, 0.5, q, 0.02, -0.01, 0.015, 0.01, -0.02, 0.005;
  return camera;
}

TEST(QuaternionJacobians, RotationVector) {
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(0.3, -0.2, 0.5), Eigen::Vector3d(1e-3, 2e-3, -1e-3), Eigen::Vector3d(2.0, 1.0, -0.5)}) {
    Eigen::Matrix<double, 4, 3> analytic;
    const Quaternion q = quaternion_from_rotation_vector(v, &analytic);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    const Eigen::MatrixXd numeric =
        numeric_jacobian([](const Eigen::VectorXd& x) { return Eigen::VectorXd(quaternion_from_rotation_vector(x)); }, v);
    EXPECT_LT(relative_difference(analytic, numeric), kTolerance) << v.transpose();
  }
  // At zero the small-angle branch must agree with the limit of the general one.
  Eigen::Matrix<double, 4, 3> at_zero;
  quaternion_from_rotation_vector(Eigen::Vector3d::Zero(), &at_zero);
  Eigen::Matrix<double, 4, 3> near_zero;
  quaternion_from_rotation_vector(Eigen::Vector3d(1e-7, 0, 0), &near_zero);
  EXPECT_LT((at_zero - near_zero).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(QuaternionJacobians, RotationMatchesEigenAndDerivativesMatchNumeric) {
  std::mt19937_64 random(3);
  const Eigen::Vector3d v(0.4, -1.2, 2.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Quaternion q = random_unit_quaternion(random);
    EXPECT_LT((rotation_matrix(q) - to_eigen(q).toRotationMatrix()).norm(), 1e-14);
    EXPECT_LT((left_product_matrix(q) * Quaternion(0.1, 0.2, 0.3, 0.4) -
               from_eigen(to_eigen(q) * Eigen::Quaterniond(0.1, 0.2, 0.3, 0.4))).norm(), 1e-15);
    EXPECT_LT((right_product_matrix(q) * Quaternion(0.1, 0.2, 0.3, 0.4) -
               from_eigen(Eigen::Quaterniond(0.1, 0.2, 0.3, 0.4) * to_eigen(q))).norm(), 1e-15);
    const auto rotate = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(rotation_matrix(x) * v); };
    const auto rotate_back = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(rotation_matrix(x).transpose() * v); };
    EXPECT_LT(relative_difference(rotate_jacobian(q, v), numeric_jacobian(rotate, q)), kTolerance);
    EXPECT_LT(relative_difference(rotate_transposed_jacobian(q, v), numeric_jacobian(rotate_back, q)), kTolerance);
    const Quaternion unnormalised = 1.7 * q;
    const auto normalise = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(x / x.norm()); };
    EXPECT_LT(relative_difference(normalisation_jacobian(unnormalised), numeric_jacobian(normalise, unnormalised)), kTolerance);
  }
}

TEST(InverseDepthJacobians, RayAnglesAndPoint) {
  Eigen::Matrix<double, 3, 2> d_ray;
  inverse_depth_ray(0.4, -0.3, &d_ray);
  const auto ray = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(inverse_depth_ray(x[0], x[1])); };
  EXPECT_LT(relative_difference(d_ray, numeric_jacobian(ray, Eigen::Vector2d(0.4, -0.3))), kTolerance);

  const Eigen::Vector3d direction(0.3, -0.4, 1.2);
  Eigen::Matrix<double, 2, 3> d_angles;
  const Eigen::Vector2d angles = ray_angles(direction, &d_angles);
  EXPECT_LT((inverse_depth_ray(angles[0], angles[1]) - direction.normalized()).norm(), 1e-15);
  const auto to_angles = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(ray_angles(x)); };
  EXPECT_LT(relative_difference(d_angles, numeric_jacobian(to_angles, direction)), kTolerance);

  InverseDepthVector feature;
  feature << 0.1, 0.2, -0.3, 0.4, -0.3, 0.25;
  Eigen::Matrix<double, 3, 6> d_point;
  inverse_depth_point(feature, &d_point);
  const auto point = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(inverse_depth_point(x)); };
  EXPECT_LT(relative_difference(d_point, numeric_jacobian(point, feature)), kTolerance);
}

TEST(PropagationJacobians, TransitionAndNoise) {
  const ProcessNoise noise;
  CameraVector turning_fast = moving_camera();
  turning_fast.segment<3>(cb::angular_velocity) << 0.3, -0.2, 0.1;
  for (const double dt : {1.0, 2.5}) {
    for (const CameraVector& camera : {moving_camera(), turning_fast}) {
      const CameraPrediction prediction = predict_camera(camera, dt, noise);
      const auto f = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(predict_camera(x, dt, noise).camera); };
      EXPECT_LT(relative_difference(prediction.jacobian, numeric_jacobian(f, camera)), kTolerance) << "dt " << dt;

      // G = d f / d (V, Omega) with the impulses added to v and w; Q = G diag(sigma^2 dt^2) G^T.
      const auto with_impulses = [&](const Eigen::VectorXd& impulses) {
        CameraVector pushed = camera;
        pushed.segment<3>(cb::velocity) += impulses.head<3>();
        pushed.segment<3>(cb::angular_velocity) += impulses.tail<3>();
        return Eigen::VectorXd(predict_camera(pushed, dt, noise).camera);
      };
      const Eigen::MatrixXd g = numeric_jacobian(with_impulses, Eigen::VectorXd::Zero(6));
      Eigen::VectorXd variances(6);
      variances << Eigen::Vector3d::Constant(std::pow(noise.linear_acceleration_std * dt, 2)),
          Eigen::Vector3d::Constant(std::pow(noise.angular_acceleration_std * dt, 2));
      const Eigen::MatrixXd expected = g * variances.asDiagonal() * g.transpose();
      EXPECT_LT((prediction.noise - expected).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  // Zero angular velocity: the small-angle branch.
  CameraVector still = moving_camera();
  still.segment<3>(cb::angular_velocity).setZero();
  const auto f = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(predict_camera(x, 1.0, noise).camera); };
  EXPECT_LT(relative_difference(predict_camera(still, 1.0, noise).jacobian, numeric_jacobian(f, still)), 1e-6);
}

TEST(PropagationJacobians, StructuredCovarianceUpdateEqualsDenseOne) {
  FilterState state;
  state.mean().head<cb::size>() = moving_camera();
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal;
  // Two features, then a random SPD covariance.
  for (int i = 0; i < 2; ++i) {
    state.add_feature(FeatureKind::InverseDepth, InverseDepthVector::Random(), Eigen::MatrixXd::Zero(6, state.dimension()),
                      Eigen::MatrixXd::Identity(6, 6), 0);
  }
  const Eigen::Index n = state.dimension();
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(random);
  state.covariance() = a * a.transpose();
  const ProcessNoise noise;
  const CameraPrediction prediction = predict_camera(state.camera(), 1.0, noise);
  Eigen::MatrixXd f = Eigen::MatrixXd::Identity(n, n);
  f.topLeftCorner<cb::size, cb::size>() = prediction.jacobian;
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, n);
  q.topLeftCorner<cb::size, cb::size>() = prediction.noise;
  const Eigen::MatrixXd expected = f * state.covariance() * f.transpose() + q;
  propagate(state, 1.0, noise);
  EXPECT_LT((state.covariance() - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_TRUE(state.covariance() == state.covariance().transpose());
}

// A state with one inverse-depth and one XYZ feature in front of the camera.
FilterState state_with_two_features() {
  FilterState state;
  state.mean().head<cb::size>() = moving_camera();
  const Eigen::Vector3d r = state.position();
  InverseDepthVector inverse_depth;
  const Eigen::Vector2d angles = ray_angles(rotation_matrix(state.orientation()) * Eigen::Vector3d(0.1, -0.05, 1.0));
  inverse_depth << r + Eigen::Vector3d(-0.05, 0.02, 0.01), angles, 0.4;
  state.add_feature(FeatureKind::InverseDepth, inverse_depth, Eigen::MatrixXd::Zero(6, state.dimension()),
                    Eigen::MatrixXd::Identity(6, 6), 0);
  const Eigen::Vector3d point = r + rotation_matrix(state.orientation()) * Eigen::Vector3d(-0.4, 0.3, 2.5);
  state.add_feature(FeatureKind::Xyz, point, Eigen::MatrixXd::Zero(3, state.dimension()), Eigen::MatrixXd::Identity(3, 3), 0);
  return state;
}

TEST(MeasurementJacobians, InverseDepthAndXyzMatchNumeric) {
  const PinholeCamera camera(test::freiburg1_calibration());
  const FilterState state = state_with_two_features();
  for (const FeatureSlot& slot : state.features()) {
    const std::optional<MeasurementPrediction> prediction = predict_measurement(state, slot, camera, 1.0);
    ASSERT_TRUE(prediction);
    ASSERT_TRUE(camera.in_image(prediction->pixel));
    const auto h = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(*predict_pixel(x, slot, camera)); };
    const Eigen::MatrixXd numeric = numeric_jacobian(h, state.mean());
    EXPECT_LT(relative_difference(prediction->camera_jacobian, numeric.leftCols<cb::pose_size>()), kTolerance);
    EXPECT_LT(relative_difference(prediction->feature_jacobian.leftCols(slot.size()), numeric.middleCols(slot.offset, slot.size())),
              kTolerance);
    // Everything else - velocities and the other feature - does not move the pixel.
    Eigen::MatrixXd rest = numeric;
    rest.leftCols<cb::pose_size>().setZero();
    rest.middleCols(slot.offset, slot.size()).setZero();
    EXPECT_LT(rest.cwiseAbs().maxCoeff(), 1e-9);
    // S = H P H^T + R against the dense product.
    Eigen::MatrixXd dense_h = Eigen::MatrixXd::Zero(2, state.dimension());
    dense_h.leftCols<cb::pose_size>() = prediction->camera_jacobian;
    dense_h.middleCols(slot.offset, slot.size()) = prediction->feature_jacobian.leftCols(slot.size());
    const Eigen::Matrix2d expected = dense_h * state.covariance() * dense_h.transpose() + Eigen::Matrix2d::Identity();
    EXPECT_LT((prediction->innovation_covariance - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(InitialisationJacobians, PoseAndPixelMatchNumeric) {
  const PinholeCamera camera(test::freiburg1_calibration());
  const CameraVector camera_state = moving_camera();
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(100.5, 80.25), Eigen::Vector2d(320, 240), Eigen::Vector2d(600, 450)}) {
    const std::optional<NewInverseDepthFeature> feature = inverse_depth_from_pixel(camera_state, pixel, camera, 1.0);
    ASSERT_TRUE(feature);
    const auto of_pose = [&](const Eigen::VectorXd& pose) {
      CameraVector moved = camera_state;
      moved.head<cb::pose_size>() = pose;
      return Eigen::VectorXd(inverse_depth_from_pixel(moved, pixel, camera, 1.0)->parameters);
    };
    const auto of_pixel = [&](const Eigen::VectorXd& p) {
      return Eigen::VectorXd(inverse_depth_from_pixel(camera_state, p, camera, 1.0)->parameters);
    };
    EXPECT_LT(relative_difference(feature->d_pose, numeric_jacobian(of_pose, camera_state.head<cb::pose_size>())), kTolerance);
    EXPECT_LT(relative_difference(feature->d_pixel, numeric_jacobian(of_pixel, pixel, 1e-4)), kTolerance);
    // The feature's ray projects back onto the pixel.
    FilterState state;
    state.mean().head<cb::size>() = camera_state;
    state.add_feature(FeatureKind::InverseDepth, feature->parameters, Eigen::MatrixXd::Zero(6, state.dimension()),
                      Eigen::MatrixXd::Identity(6, 6), 0);
    EXPECT_LT((*predict_pixel(state.mean(), state.features()[0], camera) - pixel).norm(), 1e-9);
  }
}

TEST(InitialisationJacobians, AugmentedCovarianceEqualsDenseTransform) {
  const PinholeCamera camera(test::freiburg1_calibration());
  FilterState state = state_with_two_features();
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal;
  const Eigen::Index n = state.dimension();
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(random);
  state.covariance() = 0.01 * a * a.transpose();
  const Eigen::MatrixXd before = state.covariance();
  const Eigen::Vector2d pixel(250.0, 300.0);
  const InverseDepthPrior prior{1.0, 1.0};
  const double pixel_variance = 2.0;
  const NewInverseDepthFeature feature = *inverse_depth_from_pixel(state.camera(), pixel, camera, prior.rho);
  ASSERT_TRUE(add_inverse_depth_feature(state, pixel, camera, prior, pixel_variance, 0));

  // Dense: [x; y] = g(x, pixel, rho), P_new = J blockdiag(P, R, sigma_rho^2) J^T.
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 3, n + 3);
  augmented.topLeftCorner(n, n) = before;
  augmented.block<2, 2>(n, n) = pixel_variance * Eigen::Matrix2d::Identity();
  augmented(n + 2, n + 2) = prior.rho_std * prior.rho_std;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n + 6, n + 3);
  j.topLeftCorner(n, n).setIdentity();
  j.block<6, cb::pose_size>(n, 0) = feature.d_pose;
  j.block<6, 2>(n, n) = feature.d_pixel;
  j(n + 5, n + 2) = 1.0;
  const Eigen::MatrixXd expected = j * augmented * j.transpose();
  EXPECT_LT((state.covariance() - expected).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace kazeslam::slam
