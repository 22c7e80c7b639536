#include "kazeslam/render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "random.hpp"

namespace kazeslam::render {

namespace {

// A pixel whose ray hits another surface than a 4-neighbour's lies on a geometric edge; over the exposure
// it is sampled by at least this many rays: a 4x4 grid in a sharp frame, coarser grids in each of several
// sub-frames (which are shifted against each other by their jitter).
constexpr int kEdgeRaysPerFrame = 16;

// Sub-frame i shifts its rays by the i-th point of the R2 low-discrepancy sequence (Roberts 2018: fractional
// parts of i / g and i / g^2, g the plastic number), centred on the pixel; the first sub-frame is unshifted.
constexpr double kPlasticNumber = 1.32471795724474602596;

// The smallest grid that, over all sub-frames, puts kEdgeRaysPerFrame rays into an edge pixel.
int edge_grid_for(int subframes) {
  return static_cast<int>(std::ceil(std::sqrt(static_cast<double>(kEdgeRaysPerFrame) / subframes)));
}

Eigen::Vector2d subframe_jitter(int index) {
  const auto centred_fraction = [](double x) { return x - std::floor(x + 0.5); };
  return {centred_fraction(index / kPlasticNumber), centred_fraction(index / (kPlasticNumber * kPlasticNumber))};
}

// The motion probe: pixels per axis, and poses across the exposure (the path bends within a frame only
// through rotation-translation coupling and acceleration, which 8 segments follow closely).
constexpr int kProbeColumns = 16;
constexpr int kProbeRows = 12;
constexpr int kProbeSegments = 8;

// Points closer than this to the camera plane are not projected (they would land far outside the image).
constexpr double kMinProbeDepth = 1e-3;

eval::StampedPose pose_at(const eval::Trajectory& trajectory, double time) {
  const double clamped = std::clamp(time, trajectory.front().stamp, trajectory.back().stamp);
  return *eval::interpolate(trajectory, clamped);
}

WorldRay world_ray(const eval::StampedPose& pose, const Eigen::Matrix3d& rotation, const PixelRay& ray) {
  return {pose.position, rotation * ray.direction, rotation * ray.d_dx, rotation * ray.d_dy};
}

template <typename Body>
void for_each_row(int rows, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& range) {
    for (int row = range.begin(); row != range.end(); ++row) body(row);
  });
}

}  // namespace

FrameRenderer::FrameRenderer(const Scene& scene, const CameraModel& camera) : scene_(scene), camera_(camera) {}

void FrameRenderer::accumulate(const eval::StampedPose& pose, const PixelSampling& sampling, float weight,
                               cv::Mat1f& sum, cv::Mat1f& values, cv::Mat1i& surfaces) const {
  const Eigen::Matrix3d rotation = pose.orientation.toRotationMatrix();
  const int width = camera_.width();
  const int height = camera_.height();
  // Shifted rays come from the pixel's ray differentials: the undistortion linearised, exact to far below a
  // pixel within one pixel.
  const auto shifted_ray = [&](const PixelRay& pixel, const Eigen::Vector2d& offset, double footprint_scale) {
    WorldRay ray = world_ray(pose, rotation, pixel);
    ray.direction += offset.x() * ray.d_dx + offset.y() * ray.d_dy;
    ray.d_dx *= footprint_scale;
    ray.d_dy *= footprint_scale;
    return ray;
  };
  for_each_row(height, [&](int row) {
    float* value_row = values[row];
    int* surface_row = surfaces[row];
    for (int column = 0; column < width; ++column) {
      const SurfaceSample sample = scene_.trace(shifted_ray(camera_.ray(column, row), sampling.jitter, 1.0));
      value_row[column] = sample.value;
      surface_row[column] = sample.surface;
    }
  });
  const int grid = sampling.edge_grid;
  const double cell = 1.0 / grid;
  for_each_row(height, [&](int row) {
    float* sum_row = sum[row];
    for (int column = 0; column < width; ++column) {
      const int surface = surfaces(row, column);
      const bool on_edge = (column > 0 && surfaces(row, column - 1) != surface) ||
                           (column + 1 < width && surfaces(row, column + 1) != surface) ||
                           (row > 0 && surfaces(row - 1, column) != surface) ||
                           (row + 1 < height && surfaces(row + 1, column) != surface);
      float value = values(row, column);
      if (on_edge && grid > 1) {
        const PixelRay& pixel = camera_.ray(column, row);
        float edge_sum = 0.0f;
        for (int j = 0; j < grid; ++j) {
          for (int i = 0; i < grid; ++i) {
            // Cell centres of a regular grid over the pixel, shifted by the sub-frame's jitter.
            const Eigen::Vector2d offset =
                cell * (Eigen::Vector2d(i - 0.5 * (grid - 1), j - 0.5 * (grid - 1)) + sampling.jitter);
            edge_sum += scene_.trace(shifted_ray(pixel, offset, cell)).value;
          }
        }
        value = edge_sum / static_cast<float>(grid * grid);
      }
      sum_row[column] += weight * value;
    }
  });
}

cv::Mat1f FrameRenderer::render_sharp(const eval::StampedPose& pose) const {
  cv::Mat1f sum(camera_.height(), camera_.width(), 0.0f);
  cv::Mat1f values(sum.size());
  cv::Mat1i surfaces(sum.size());
  PixelSampling sampling;
  sampling.edge_grid = edge_grid_for(1);
  accumulate(pose, sampling, 1.0f, sum, values, surfaces);
  return sum;
}

double FrameRenderer::image_path_length(const std::vector<eval::StampedPose>& poses) const {
  if (poses.size() < 2) return 0.0;
  const eval::StampedPose& middle = poses[poses.size() / 2];
  const Eigen::Matrix3d middle_rotation = middle.orientation.toRotationMatrix();
  std::vector<Eigen::Matrix3d> world_to_camera;
  for (const eval::StampedPose& pose : poses) {
    world_to_camera.push_back(pose.orientation.toRotationMatrix().transpose());
  }
  double longest = 0.0;
  for (int j = 0; j < kProbeRows; ++j) {
    for (int i = 0; i < kProbeColumns; ++i) {
      const int column = ((2 * i + 1) * camera_.width()) / (2 * kProbeColumns);
      const int row = ((2 * j + 1) * camera_.height()) / (2 * kProbeRows);
      const WorldRay ray = world_ray(middle, middle_rotation, camera_.ray(column, row));
      const SurfaceSample hit = scene_.trace(ray);
      if (hit.surface < 0) continue;
      const Eigen::Vector3d point = ray.origin + hit.t * ray.direction;
      double path = 0.0;
      Eigen::Vector2d previous;
      bool visible = true;
      for (std::size_t k = 0; k < poses.size(); ++k) {
        const Eigen::Vector3d in_camera = world_to_camera[k] * (point - poses[k].position);
        visible = in_camera.z() > kMinProbeDepth;
        if (!visible) break;
        const Eigen::Vector2d pixel = camera_.project(in_camera);
        if (k > 0) path += (pixel - previous).norm();
        previous = pixel;
      }
      if (visible) longest = std::max(longest, path);
    }
  }
  return longest;
}

RenderedFrame FrameRenderer::render(const eval::Trajectory& trajectory, double stamp,
                                    const ExposureSettings& settings) const {
  if (trajectory.empty() || stamp < trajectory.front().stamp || stamp > trajectory.back().stamp) {
    throw std::invalid_argument("frame stamp " + std::to_string(stamp) + " lies outside the trajectory");
  }
  if (!(settings.max_blur_step_px > 0.0)) throw std::invalid_argument("the blur step must be positive");
  RenderedFrame frame;
  const double exposure = std::max(settings.exposure_s, 0.0);
  const double shutter_open = stamp - 0.5 * exposure;
  if (exposure > 0.0) {
    std::vector<eval::StampedPose> probe;
    for (int k = 0; k <= kProbeSegments; ++k) {
      probe.push_back(pose_at(trajectory, shutter_open + exposure * k / kProbeSegments));
    }
    frame.blur_px = image_path_length(probe);
    const double needed = std::ceil(frame.blur_px / settings.max_blur_step_px);
    frame.subframes =
        static_cast<int>(std::clamp(needed, 1.0, static_cast<double>(std::max(settings.max_subframes, 1))));
  }

  cv::Mat1f sum(camera_.height(), camera_.width(), 0.0f);
  cv::Mat1f values(sum.size());
  cv::Mat1i surfaces(sum.size());
  const float weight = 1.0f / static_cast<float>(frame.subframes);
  PixelSampling sampling;
  sampling.edge_grid = edge_grid_for(frame.subframes);
  for (int i = 0; i < frame.subframes; ++i) {
    // Sub-frames at the centres of equal slices of the exposure (a box-shaped shutter).
    const double time = exposure > 0.0 ? shutter_open + exposure * (i + 0.5) / frame.subframes : stamp;
    sampling.jitter = subframe_jitter(i);
    accumulate(pose_at(trajectory, time), sampling, weight, sum, values, surfaces);
  }

  // Noise keyed by (seed, stamp in microseconds, pixel): the same frame gets the same noise whatever the
  // thread count or the other frames rendered.
  const std::uint64_t frame_key =
      detail::hash_combine(settings.seed, static_cast<std::uint64_t>(std::llround(stamp * 1e6)));
  frame.image.create(sum.size());
  const int width = camera_.width();
  for_each_row(camera_.height(), [&](int row) {
    const float* sum_row = sum[row];
    std::uint8_t* out = frame.image[row];
    for (int column = 0; column < width; ++column) {
      double value = sum_row[column];
      if (settings.noise_sigma > 0.0) {
        const auto pixel =
            static_cast<std::uint64_t>(row) * static_cast<std::uint64_t>(width) + static_cast<std::uint64_t>(column);
        value += settings.noise_sigma * detail::gaussian_from_key(detail::hash_combine(frame_key, pixel));
      }
      out[column] = cv::saturate_cast<std::uint8_t>(value);
    }
  });
  return frame;
}

}  // namespace kazeslam::render
