// Renders frames of a scene along a camera trajectory: ray casting per pixel (TBB over rows), texture
// antialiasing by mip-mapping over the ray footprint, geometric edges antialiased by supersampling (16 rays
// per edge pixel over the exposure), motion blur by integrating sub-frames over the exposure, and Gaussian
// sensor noise.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "kazeslam/eval/trajectory.hpp"
#include "kazeslam/render/camera.hpp"
#include "kazeslam/render/scene.hpp"

namespace kazeslam::render {

struct ExposureSettings {
  double exposure_s = 0.0;        // shutter open over [stamp - exposure/2, stamp + exposure/2]
  double noise_sigma = 0.0;       // standard deviation of the additive Gaussian noise, in grey levels
  std::uint64_t seed = 0;         // noise seed; the noise of a frame depends only on (seed, stamp)
  double max_blur_step_px = 1.0;  // sub-frames are added until consecutive ones move less than this...
  int max_subframes = 64;         // ...or this many are reached
};

struct RenderedFrame {
  cv::Mat1b image;
  int subframes = 1;     // sub-frames integrated
  double blur_px = 0.0;  // estimated longest image path of a scene point over the exposure
};

// Pixel (column, row) of a rendered image is centred on image coordinates (column, row), so a world point
// appears at CameraModel::project() of it. Every pixel is computed independently, so images do not depend
// on the number of threads.
class FrameRenderer {
 public:
  // Keeps references: scene and camera must outlive the renderer.
  FrameRenderer(const Scene& scene, const CameraModel& camera);

  // Grey levels of the scene seen from `pose` (camera-to-world), unquantised, without blur or noise.
  cv::Mat1f render_sharp(const eval::StampedPose& pose) const;

  // The longest path, in pixels, along which a scene point seen from the middle pose moves through the
  // image over `poses` (visited in order); a 16x12 grid of pixels probes the scene.
  double image_path_length(const std::vector<eval::StampedPose>& poses) const;

  // The frame at `stamp`: sub-frames from poses interpolated along the trajectory over the exposure (times
  // clamped to its first and last stamps), as many as keep consecutive sub-frames within
  // max_blur_step_px of each other, averaged; then noise and rounding to 8 bits.
  // Throws std::invalid_argument when the trajectory is empty, the stamp lies outside it or the blur step is
  // not positive.
  RenderedFrame render(const eval::Trajectory& trajectory, double stamp, const ExposureSettings& settings) const;

 private:
  // Where one sub-frame samples each pixel: `jitter` shifts the rays within the pixel (in pixels), and edge
  // pixels average an edge_grid x edge_grid grid of rays (shifted by jitter / edge_grid).
  struct PixelSampling {
    Eigen::Vector2d jitter = Eigen::Vector2d::Zero();
    int edge_grid = 1;
  };

  // Adds weight * (the image seen from pose) to `sum`; `values` and `surfaces` are scratch buffers.
  void accumulate(const eval::StampedPose& pose, const PixelSampling& sampling, float weight, cv::Mat1f& sum,
                  cv::Mat1f& values, cv::Mat1i& surfaces) const;

  const Scene& scene_;
  const CameraModel& camera_;
};

}  // namespace kazeslam::render
