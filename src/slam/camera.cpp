// Pinhole projection with radial-tangential distortion and its inverse; Jacobians by hand, checked against
// numeric differentiation in tests/slam/test_camera.cpp.
#include "kazeslam/slam/camera.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace kazeslam::slam {

namespace {

void validate_intrinsics(const io::Calibration& c) {
  const std::pair<const char*, double> values[] = {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"k1", c.k1},
                                                   {"k2", c.k2}, {"p1", c.p1}, {"p2", c.p2}, {"k3", c.k3}};
  for (const auto& [name, value] : values) {
    if (!std::isfinite(value)) throw std::invalid_argument(std::string("camera intrinsics: ") + name + " is not finite");
  }
  if (c.fx <= 0 || c.fy <= 0) throw std::invalid_argument("camera intrinsics: fx and fy must be positive");
  if (c.width <= 0 || c.height <= 0) throw std::invalid_argument("camera intrinsics: width and height must be positive");
}

}  // namespace

PinholeCamera::PinholeCamera(const io::Calibration& calibration) : calibration_(calibration) {
  validate_intrinsics(calibration_);
  // Every pixel must have a ray, or the filter would lose features without a reason. A distortion that
  // folds over does so first towards the border, so a grid of 9 x 9 pixels with the corners and edges
  // finds it (a k1 of 1e30 otherwise left every frame without features).
  constexpr int kGrid = 8;
  for (int i = 0; i <= kGrid; ++i) {
    for (int j = 0; j <= kGrid; ++j) {
      const Eigen::Vector2d pixel(static_cast<double>(calibration_.width - 1) * i / kGrid,
                                  static_cast<double>(calibration_.height - 1) * j / kGrid);
      if (!back_project(pixel)) {
        std::ostringstream message;
        message << "camera intrinsics: the lens distortion cannot be inverted at pixel (" << pixel.x() << ", "
                << pixel.y() << ") of the " << calibration_.width << "x" << calibration_.height
                << " image: the distortion model folds over inside it";
        throw std::invalid_argument(message.str());
      }
    }
  }
}

Eigen::Vector2d PinholeCamera::distort(const Eigen::Vector2d& undistorted, Eigen::Matrix2d* jacobian) const {
  const auto& c = calibration_;
  const double x = undistorted.x(), y = undistorted.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  if (jacobian) {
    // d radial / d x = radial_slope * x, likewise for y.
    const double radial_slope = 2.0 * c.k1 + r2 * (4.0 * c.k2 + 6.0 * c.k3 * r2);
    (*jacobian)(0, 0) = radial + radial_slope * x * x + 2.0 * c.p1 * y + 6.0 * c.p2 * x;
    (*jacobian)(0, 1) = radial_slope * x * y + 2.0 * c.p1 * x + 2.0 * c.p2 * y;
    (*jacobian)(1, 0) = (*jacobian)(0, 1);
    (*jacobian)(1, 1) = radial + radial_slope * y * y + 6.0 * c.p1 * y + 2.0 * c.p2 * x;
  }
  return {x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x),
          y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y};
}

std::optional<Eigen::Vector2d> PinholeCamera::undistort(const Eigen::Vector2d& distorted, Eigen::Matrix2d* jacobian,
                                                        const Eigen::Vector2d* start) const {
  constexpr int kMaxIterations = 30;
  constexpr double kTolerance = 1e-13;  // normalised units: 1e-10 px at f = 1000
  Eigen::Vector2d estimate = start != nullptr ? *start : distorted;
  Eigen::Matrix2d distort_jacobian;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Eigen::Vector2d residual = distort(estimate, &distort_jacobian) - distorted;
    if (!(distort_jacobian.determinant() > 0.0)) return std::nullopt;
    if (residual.norm() < kTolerance) {
      if (jacobian) *jacobian = distort_jacobian.inverse();
      return estimate;
    }
    estimate -= distort_jacobian.inverse() * residual;
  }
  return std::nullopt;
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* jacobian) const {
  if (!(point.z() > 0.0)) return std::nullopt;
  const double inverse_z = 1.0 / point.z();
  const Eigen::Vector2d normalised = point.head<2>() * inverse_z;
  Eigen::Matrix2d distort_jacobian;
  const Eigen::Vector2d distorted = distort(normalised, &distort_jacobian);
  if (!(distort_jacobian.determinant() > 0.0)) return std::nullopt;
  const auto& c = calibration_;
  if (jacobian) {
    Eigen::Matrix<double, 2, 3> d_normalised;
    d_normalised << inverse_z, 0.0, -normalised.x() * inverse_z, 0.0, inverse_z, -normalised.y() * inverse_z;
    *jacobian = Eigen::Vector2d(c.fx, c.fy).asDiagonal() * distort_jacobian * d_normalised;
  }
  return Eigen::Vector2d(c.fx * distorted.x() + c.cx, c.fy * distorted.y() + c.cy);
}

std::optional<Eigen::Vector3d> PinholeCamera::back_project_near(const Eigen::Vector2d& pixel, const Eigen::Vector3d& near) const {
  const Eigen::Vector2d start = near.head<2>() / near.z();
  return ray_through(pixel, nullptr, &start);
}

std::optional<Eigen::Vector3d> PinholeCamera::back_project(const Eigen::Vector2d& pixel, Eigen::Matrix<double, 3, 2>* jacobian) const {
  return ray_through(pixel, jacobian, nullptr);
}

std::optional<Eigen::Vector3d> PinholeCamera::ray_through(const Eigen::Vector2d& pixel, Eigen::Matrix<double, 3, 2>* jacobian,
                                                          const Eigen::Vector2d* start) const {
  const auto& c = calibration_;
  const Eigen::Vector2d distorted((pixel.x() - c.cx) / c.fx, (pixel.y() - c.cy) / c.fy);
  Eigen::Matrix2d undistort_jacobian;
  const std::optional<Eigen::Vector2d> normalised = undistort(distorted, jacobian ? &undistort_jacobian : nullptr, start);
  if (!normalised) return std::nullopt;
  if (jacobian) {
    jacobian->topRows<2>() = undistort_jacobian * Eigen::Vector2d(1.0 / c.fx, 1.0 / c.fy).asDiagonal();
    jacobian->row(2).setZero();
  }
  return Eigen::Vector3d(normalised->x(), normalised->y(), 1.0);
}

bool PinholeCamera::in_image(const Eigen::Vector2d& pixel, double margin) const {
  return pixel.x() >= margin && pixel.y() >= margin && pixel.x() <= calibration_.width - 1 - margin &&
         pixel.y() <= calibration_.height - 1 - margin;
}

}  // namespace kazeslam::slam
