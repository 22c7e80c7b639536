// The camera model: distortion round trip, Jacobians against numeric differentiation, agreement with
// OpenCV's projectPoints, invalid intrinsics.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "kazeslam/slam/camera.hpp"
#include "support/exception_message.hpp"
#include "numeric_jacobian.hpp"
#include "synthetic_world.hpp"

namespace kazeslam::slam {
namespace {

using test::numeric_jacobian;
using test::relative_difference;

class CameraTest : public ::testing::Test {
 protected:
  PinholeCamera camera{test::freiburg1_calibration()};
  // Normalised points over the whole image of the freiburg1 camera, corners included.
  std::vector<Eigen::Vector2d> normalised_points() const {
    std::vector<Eigen::Vector2d> points;
    for (double x = -0.62; x <= 0.62; x += 0.155) {
      for (double y = -0.5; y <= 0.5; y += 0.125) points.emplace_back(x, y);
    }
    return points;
  }
};

TEST_F(CameraTest, UndistortInvertsDistort) {
  for (const Eigen::Vector2d& point : normalised_points()) {
    const std::optional<Eigen::Vector2d> back = camera.undistort(camera.distort(point));
    ASSERT_TRUE(back) << point.transpose();
    EXPECT_LT((*back - point).norm(), 1e-12) << point.transpose();
  }
}

TEST_F(CameraTest, DistortAndUndistortJacobiansMatchNumeric) {
  for (const Eigen::Vector2d& point : normalised_points()) {
    Eigen::Matrix2d analytic;
    const Eigen::Vector2d distorted = camera.distort(point, &analytic);
    const Eigen::MatrixXd numeric = numeric_jacobian([&](const Eigen::VectorXd& x) { return Eigen::VectorXd(camera.distort(x)); }, point);
    EXPECT_LT(relative_difference(analytic, numeric), 1e-8) << point.transpose();

    Eigen::Matrix2d inverse;
    ASSERT_TRUE(camera.undistort(distorted, &inverse));
    const Eigen::MatrixXd numeric_inverse =
        numeric_jacobian([&](const Eigen::VectorXd& x) { return Eigen::VectorXd(*camera.undistort(x)); }, distorted);
    EXPECT_LT(relative_difference(inverse, numeric_inverse), 1e-7) << point.transpose();
    EXPECT_LT((inverse * analytic - Eigen::Matrix2d::Identity()).norm(), 1e-12);
  }
}

TEST_F(CameraTest, ProjectAndBackProjectJacobiansMatchNumeric) {
  for (const Eigen::Vector2d& point : normalised_points()) {
    const Eigen::Vector3d camera_point = 2.5 * Eigen::Vector3d(point.x(), point.y(), 1.0);
    Eigen::Matrix<double, 2, 3> analytic;
    const std::optional<Eigen::Vector2d> pixel = camera.project(camera_point, &analytic);
    ASSERT_TRUE(pixel);
    const Eigen::MatrixXd numeric = numeric_jacobian(
        [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(*camera.project(Eigen::Vector3d(x))); }, camera_point);
    EXPECT_LT(relative_difference(analytic, numeric), 1e-7);

    Eigen::Matrix<double, 3, 2> back_analytic;
    const std::optional<Eigen::Vector3d> ray = camera.back_project(*pixel, &back_analytic);
    ASSERT_TRUE(ray);
    EXPECT_LT((*ray - camera_point / camera_point.z()).norm(), 1e-11);
    const Eigen::MatrixXd back_numeric = numeric_jacobian(
        [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(*camera.back_project(Eigen::Vector2d(x))); }, *pixel, 1e-4);
    EXPECT_LT(relative_difference(back_analytic, back_numeric), 1e-7);
  }
}

TEST_F(CameraTest, ProjectionAgreesWithOpenCv) {
  const auto& c = camera.calibration();
  const cv::Matx33d k(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Vec<double, 5> distortion(c.k1, c.k2, c.p1, c.p2, c.k3);
  std::vector<cv::Point3d> object;
  for (const Eigen::Vector2d& point : normalised_points()) object.emplace_back(point.x() * 3.0, point.y() * 3.0, 3.0);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(object, cv::Vec3d::all(0), cv::Vec3d::all(0), k, distortion, expected);
  for (std::size_t i = 0; i < object.size(); ++i) {
    const std::optional<Eigen::Vector2d> pixel = camera.project({object[i].x, object[i].y, object[i].z});
    ASSERT_TRUE(pixel);
    EXPECT_NEAR(pixel->x(), expected[i].x, 1e-9);
    EXPECT_NEAR(pixel->y(), expected[i].y, 1e-9);
  }
}

TEST_F(CameraTest, PointsBehindTheCameraDoNotProject) {
  EXPECT_FALSE(camera.project({0.1, 0.1, -1.0}));
  EXPECT_FALSE(camera.project({0.1, 0.1, 0.0}));
}

TEST(PinholeCamera, InvalidIntrinsicsThrowNamingTheField) {
  io::Calibration c = test::freiburg1_calibration();
  c.k2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(
      {
        try {
          PinholeCamera camera(c);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("k2"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  c = test::freiburg1_calibration();
  c.width = 0;
  EXPECT_THROW(PinholeCamera{c}, std::invalid_argument);
}

TEST(PinholeCamera, ADistortionThatFoldsOverInsideTheImageThrowsNamingThePixel) {
  io::Calibration c = test::freiburg1_calibration();
  c.k1 = 1e30;  // no ray for any pixel off the principal point
  const std::string message = test::message_of<std::invalid_argument>([&] { PinholeCamera camera(c); });
  EXPECT_NE(message.find("cannot be inverted at pixel (0, 0) of the 640x480 image"), std::string::npos) << message;
  c = test::freiburg1_calibration();
  c.k1 = -2.0;  // barrel distortion so strong that the image's corners fold back
  EXPECT_THROW(PinholeCamera{c}, std::invalid_argument);
  EXPECT_NO_THROW(PinholeCamera{test::freiburg1_calibration()});
}

}  // namespace
}  // namespace kazeslam::slam
