// The pinhole camera with OpenCV's radial-tangential distortion (k1, k2, p1, p2, k3): projection of
// camera-frame points to pixels, distortion and its iterative inverse, each with its analytic Jacobian.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "kazeslam/io/calibration.hpp"

namespace kazeslam::slam {

class PinholeCamera {
 public:
  // The calibration's intrinsics and image size (its frame rate is not the camera model's concern).
  // Throws std::invalid_argument naming the field when a value is not finite or fx, fy, width, height
  // are not positive, and naming the pixel when the distortion cannot be inverted inside the image.
  explicit PinholeCamera(const io::Calibration& calibration);

  const io::Calibration& calibration() const { return calibration_; }
  int width() const { return calibration_.width; }
  int height() const { return calibration_.height; }

  // Undistorted normalised coordinates (x/z, y/z) -> distorted ones; `jacobian` gets d distorted / d undistorted.
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted, Eigen::Matrix2d* jacobian = nullptr) const;

  // The inverse of distort() by Newton's method from `start` (default: the distorted point itself);
  // `jacobian` gets d undistorted / d distorted, the inverse of distort()'s Jacobian at the solution.
  // Nothing when the iteration does not converge (points beyond the fold of a strongly distorting model).
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& distorted, Eigen::Matrix2d* jacobian = nullptr,
                                           const Eigen::Vector2d* start = nullptr) const;

  // Camera-frame point -> pixel; `jacobian` gets d pixel / d point (2x3). Nothing for points with z <= 0
  // or where the distortion model folds over (its Jacobian is not positive definite in orientation).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* jacobian = nullptr) const;

  // Pixel -> the ray (x, y, 1) through it in the camera frame; `jacobian` gets d ray / d pixel (3x2).
  std::optional<Eigen::Vector3d> back_project(const Eigen::Vector2d& pixel, Eigen::Matrix<double, 3, 2>* jacobian = nullptr) const;
  // The same ray, with the undistortion started at the ray `near` of a nearby pixel: fewer Newton
  // iterations, for pixels around one already undistorted (the warped template of a patch).
  std::optional<Eigen::Vector3d> back_project_near(const Eigen::Vector2d& pixel, const Eigen::Vector3d& near) const;

  // Inside [margin, width - 1 - margin] x [margin, height - 1 - margin].
  bool in_image(const Eigen::Vector2d& pixel, double margin = 0.0) const;

 private:
  // back_project and back_project_near: the undistortion started at `start` when given.
  std::optional<Eigen::Vector3d> ray_through(const Eigen::Vector2d& pixel, Eigen::Matrix<double, 3, 2>* jacobian,
                                             const Eigen::Vector2d* start) const;

  io::Calibration calibration_;
};

}  // namespace kazeslam::slam
