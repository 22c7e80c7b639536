#include "kazeslam/render/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace kazeslam::render {

namespace {

// Newton on the distortion stops when the distorted point is reproduced to this many normalised units
// (1e-12 is about 5e-10 px at fx 500).
constexpr double kUndistortTolerance = 1e-12;
constexpr int kUndistortIterations = 50;

struct Distorted {
  Eigen::Vector2d point;
  Eigen::Matrix2d jacobian;  // d distorted / d undistorted
};

// OpenCV's model: radial (k1, k2, k3) and tangential (p1, p2) terms on normalised coordinates.
Distorted distort(const io::Calibration& c, const Eigen::Vector2d& undistorted) {
  const double x = undistorted.x();
  const double y = undistorted.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  const double radial_dr2 = c.k1 + r2 * (2.0 * c.k2 + 3.0 * r2 * c.k3);
  Distorted d;
  d.point = {x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x),
             y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y};
  d.jacobian << radial + 2.0 * x * x * radial_dr2 + 2.0 * c.p1 * y + 6.0 * c.p2 * x,
      2.0 * x * y * radial_dr2 + 2.0 * c.p1 * x + 2.0 * c.p2 * y,
      2.0 * x * y * radial_dr2 + 2.0 * c.p1 * x + 2.0 * c.p2 * y,
      radial + 2.0 * y * y * radial_dr2 + 6.0 * c.p1 * y + 2.0 * c.p2 * x;
  return d;
}

PixelRay undistorted_ray(const io::Calibration& c, int column, int row) {
  const Eigen::Vector2d target((column - c.cx) / c.fx, (row - c.cy) / c.fy);
  Eigen::Vector2d point = target;
  for (int iteration = 0; iteration < kUndistortIterations; ++iteration) {
    const Distorted d = distort(c, point);
    const Eigen::Vector2d residual = d.point - target;
    if (residual.norm() < kUndistortTolerance && d.jacobian.determinant() > 0.0) {
      // The pixel derivatives follow from the inverse function theorem.
      const Eigen::Matrix2d inverse = d.jacobian.inverse();
      return {Eigen::Vector3d(point.x(), point.y(), 1.0),
              Eigen::Vector3d(inverse(0, 0) / c.fx, inverse(1, 0) / c.fx, 0.0),
              Eigen::Vector3d(inverse(0, 1) / c.fy, inverse(1, 1) / c.fy, 0.0)};
    }
    point -= d.jacobian.partialPivLu().solve(residual);
  }
  throw std::invalid_argument("lens distortion cannot be inverted at pixel (" + std::to_string(column) + ", " +
                              std::to_string(row) + "): the distortion model folds over inside the image");
}

}  // namespace

io::Calibration resized_calibration(const io::Calibration& calibration, int width, int height) {
  if (width == calibration.width && height == calibration.height) return calibration;
  io::validate(calibration, "calibration to resize");
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("image size must be positive, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  const double scale_x = static_cast<double>(width) / calibration.width;
  const double scale_y = static_cast<double>(height) / calibration.height;
  io::Calibration resized = calibration;
  resized.fx *= scale_x;
  resized.fy *= scale_y;
  // Pixel centres sit at integer coordinates, so the image edge is at -0.5 in both sizes.
  resized.cx = (calibration.cx + 0.5) * scale_x - 0.5;
  resized.cy = (calibration.cy + 0.5) * scale_y - 0.5;
  resized.width = width;
  resized.height = height;
  return resized;
}

CameraModel::CameraModel(const io::Calibration& calibration) : calibration_(calibration) {
  io::validate(calibration, "camera calibration");
  rays_.reserve(static_cast<std::size_t>(calibration.width) * calibration.height);
  for (int row = 0; row < calibration.height; ++row) {
    for (int column = 0; column < calibration.width; ++column) {
      rays_.push_back(undistorted_ray(calibration, column, row));
    }
  }
}

Eigen::Vector2d CameraModel::project(const Eigen::Vector3d& point_in_camera) const {
  const Eigen::Vector2d distorted = distort(calibration_, point_in_camera.head<2>() / point_in_camera.z()).point;
  return {calibration_.fx * distorted.x() + calibration_.cx, calibration_.fy * distorted.y() + calibration_.cy};
}

}  // namespace kazeslam::render
