// The pinhole camera with OpenCV's radial-tangential distortion (k1, k2, p1, p2, k3): projection of
// camera-frame points to pixels, distortion and its iterative inverse, each with its analytic Jacobian.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "kazeslam/io/calibration.hpp"

namespace kazeslam::slam {

// The filter's own copy of the calibration (intrinsics_of converts an io::Calibration).
struct CameraIntrinsics {
  double fx = 0.0;  // focal lengths and principal point, pixels
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double k1 = 0.0;  // OpenCV's order
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;
  int width = 0;  // image size, pixels
  int height = 0;

  // Throws std::invalid_argument naming the field when a value is not finite or fx, fy, width, height
  // are not positive.
  void validate() const;
};

// The intrinsics of a calibration (file, preset or dataset).
CameraIntrinsics intrinsics_of(const io::Calibration& calibration);


class PinholeCamera {
 public:
  explicit PinholeCamera(const CameraIntrinsics& intrinsics);  // validates

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }

  // Undistorted normalised coordinates (x/z, y/z) -> distorted ones; `jacobian` gets d distorted / d undistorted.
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted, Eigen::Matrix2d* jacobian = nullptr) const;

  // The inverse of distort() by Newton's method from the distorted point itself; `jacobian` gets
  // d undistorted / d distorted, the inverse of distort()'s Jacobian at the solution. Nothing when the
  // iteration does not converge (points beyond the fold of a strongly distorting model).
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& distorted, Eigen::Matrix2d* jacobian = nullptr) const;

  // Camera-frame point -> pixel; `jacobian` gets d pixel / d point (2x3). Nothing for points with z <= 0
  // or where the distortion model folds over (its Jacobian is not positive definite in orientation).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* jacobian = nullptr) const;

  // Pixel -> the ray (x, y, 1) through it in the camera frame; `jacobian` gets d ray / d pixel (3x2).
  std::optional<Eigen::Vector3d> back_project(const Eigen::Vector2d& pixel, Eigen::Matrix<double, 3, 2>* jacobian = nullptr) const;

  // Inside [margin, width - 1 - margin] x [margin, height - 1 - margin].
  bool in_image(const Eigen::Vector2d& pixel, double margin = 0.0) const;

 private:
  CameraIntrinsics intrinsics_;
};

}  // namespace kazeslam::slam
