// The rendered camera: a pinhole with OpenCV's lens distortion (k1, k2, p1, p2, k3), in the TUM / OpenCV
// optical frame (x right, y down, z forward). Pixel (i, j) is centred at image coordinates (i, j), the
// convention of OpenCV's calibration and therefore of cx, cy.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "kazeslam/io/calibration.hpp"

namespace kazeslam::render {

// The calibration for another image size: focal lengths and principal point scaled per axis (pixel centres
// mapped onto pixel centres), distortion unchanged because it acts on normalised coordinates. The same
// calibration when the size is its own.
io::Calibration resized_calibration(const io::Calibration& calibration, int width, int height);

// The viewing ray of one pixel, in the camera frame, and how it changes from one pixel to the next.
struct PixelRay {
  Eigen::Vector3d direction;  // normalised image coordinates (x, y, 1): the point at depth 1
  Eigen::Vector3d d_dx;       // d direction / d pixel column (z component 0)
  Eigen::Vector3d d_dy;       // d direction / d pixel row
};

// The calibrated camera with the rays of all pixels precomputed: undistortion is iterative, and every
// rendered sub-frame casts the same rays from a different pose.
class CameraModel {
 public:
  // The image is calibration.width x calibration.height. Throws std::invalid_argument for a calibration that
  // fails io::validate(), or when the distortion cannot be inverted at some pixel (the model folds over
  // inside the image).
  explicit CameraModel(const io::Calibration& calibration);

  int width() const { return calibration_.width; }
  int height() const { return calibration_.height; }
  const io::Calibration& calibration() const { return calibration_; }

  // Image coordinates of a point in the camera frame (z > 0), distortion applied.
  Eigen::Vector2d project(const Eigen::Vector3d& point_in_camera) const;

  // The ray through the centre of pixel (column, row); both must lie inside the image.
  const PixelRay& ray(int column, int row) const {
    return rays_[static_cast<std::size_t>(row) * calibration_.width + column];
  }

 private:
  io::Calibration calibration_;
  std::vector<PixelRay> rays_;
};

}  // namespace kazeslam::render
