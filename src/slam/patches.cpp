// Patch storage, plane-induced warping and ZNCC search inside the gate.
#include "kazeslam/slam/patches.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include "kazeslam/slam/measurement.hpp"
#include "slam/correlation_kernels.hpp"

namespace kazeslam::slam {

void PatchOptions::validate() const {
  if (stored_size < 3 || stored_size % 2 == 0) throw std::invalid_argument("patch stored_size must be odd and at least 3");
  if (template_size < 3 || template_size % 2 == 0 || template_size > stored_size) {
    throw std::invalid_argument("patch template_size must be odd, at least 3 and not above stored_size");
  }
  if (!(min_correlation > -1.0 && min_correlation < 1.0)) throw std::invalid_argument("patch min_correlation must lie in (-1, 1)");
  if (!(min_template_std >= 0.0 && std::isfinite(min_template_std))) {
    throw std::invalid_argument("patch min_template_std must be finite and non-negative");
  }
}

StoredPatch store_patch(const cv::Mat& image, const Eigen::Vector2d& centre, const CameraPose& pose,
                        const Eigen::Vector3d& normal_world, int size) {
  StoredPatch patch;
  cv::getRectSubPix(image, cv::Size(size, size), cv::Point2f(static_cast<float>(centre.x()), static_cast<float>(centre.y())),
                    patch.pixels, CV_32F);
  patch.centre = centre;
  patch.pose = pose;
  patch.normal_world = normal_world.normalized();
  return patch;
}

namespace {

// Normalised coordinates in the current view -> homogeneous normalised coordinates in the initial view,
// through the plane n^T Y = n^T X: H = R1^T R2 + R1^T (r2 - r1) n^T R2 / (n^T (X - r2)).
std::optional<Eigen::Matrix3d> plane_homography(const StoredPatch& patch, const Eigen::Vector4d& point_world,
                                                const CameraPose& current) {
  const Eigen::Vector3d& n = patch.normal_world;
  const double w = point_world[3];
  const double scaled_distance = n.dot(point_world.head<3>() - w * current.position);  // w * n^T (X - r2)
  if (!(std::abs(scaled_distance) > 1e-12)) return std::nullopt;
  // A negative inverse distance comes from a distant feature whose rho has wandered below 0 (or a plane
  // seen from behind): its plane is taken at infinity, where the homography is the pure rotation.
  const double inverse_distance = std::max(w / scaled_distance, 0.0);
  const Eigen::Matrix3d r1_t = patch.pose.rotation.transpose();
  return Eigen::Matrix3d(r1_t * current.rotation + r1_t * (current.position - patch.pose.position) * inverse_distance *
                                                       n.transpose() * current.rotation);
}

}  // namespace

std::optional<TemplateWarp> template_warp(const StoredPatch& patch, const Eigen::Vector4d& point_world,
                                         const CameraPose& current, const Eigen::Vector2d& predicted_pixel,
                                         const PinholeCamera& camera, int template_size) {
  const std::optional<Eigen::Matrix3d> homography = plane_homography(patch, point_world, current);
  if (!homography) return std::nullopt;
  const std::optional<Eigen::Vector3d> centre_ray = camera.back_project(predicted_pixel);
  if (!centre_ray) return std::nullopt;
  const std::optional<Eigen::Vector2d> centre_image = camera.project(*homography * *centre_ray);
  if (!centre_image) return std::nullopt;

  // The exact warp (undistort, homography, distort) at the corners, edge midpoints and centre of the
  // template, offsets from the stored patch's centre pixel. The centre maps to that pixel by definition.
  const int half = template_size / 2;
  const double stored_half = (patch.pixels.cols - 1) / 2.0;
  std::array<std::array<Eigen::Vector2d, 3>, 3> samples;  // [row][column], offsets -half, 0, +half
  samples[1][1] = Eigen::Vector2d::Constant(stored_half);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      if (i == 1 && j == 1) continue;
      const Eigen::Vector2d pixel = predicted_pixel + Eigen::Vector2d((i - 1) * half, (j - 1) * half);
      const std::optional<Eigen::Vector3d> ray = camera.back_project_near(pixel, *centre_ray);
      if (!ray) return std::nullopt;
      const std::optional<Eigen::Vector2d> image = camera.project(*homography * *ray);
      if (!image) return std::nullopt;
      samples[j][i] = *image - *centre_image + Eigen::Vector2d::Constant(stored_half);
    }
  }
  // Between them, the biquadratic through the nine. The warp is smooth over a template (its third
  // derivatives are those of the lens distortion over a dozen pixels), so the interpolant stays within a
  // few thousandths of a pixel of it, well under the 1/32 px of cv::remap's own interpolation grid
  // (tests/slam/test_patches.cpp measures it against ray-plane intersection); 9 undistortions instead of
  // one per template pixel were half of the matching time.
  std::vector<std::array<double, 3>> weights(template_size);  // the Lagrange basis at offset d / half
  for (int d = -half; d <= half; ++d) {
    const double t = static_cast<double>(d) / half;
    weights[d + half] = {0.5 * t * (t - 1.0), 1.0 - t * t, 0.5 * t * (t + 1.0)};
  }
  TemplateWarp warp{cv::Mat1f(template_size, template_size), cv::Mat1f(template_size, template_size)};
  for (int y = 0; y < template_size; ++y) {
    std::array<Eigen::Vector2d, 3> column_blend;  // the three columns' samples blended along y
    for (int i = 0; i < 3; ++i) {
      column_blend[i] = weights[y][0] * samples[0][i] + weights[y][1] * samples[1][i] + weights[y][2] * samples[2][i];
    }
    for (int x = 0; x < template_size; ++x) {
      const Eigen::Vector2d in_patch =
          weights[x][0] * column_blend[0] + weights[x][1] * column_blend[1] + weights[x][2] * column_blend[2];
      if (!(in_patch.x() >= 0.0 && in_patch.y() >= 0.0 && in_patch.x() <= patch.pixels.cols - 1.0 &&
            in_patch.y() <= patch.pixels.rows - 1.0)) {
        return std::nullopt;
      }
      warp.x(y, x) = static_cast<float>(in_patch.x());
      warp.y(y, x) = static_cast<float>(in_patch.y());
    }
  }
  return warp;
}

std::optional<cv::Mat1f> predict_template(const StoredPatch& patch, const Eigen::Vector4d& point_world,
                                          const CameraPose& current, const Eigen::Vector2d& predicted_pixel,
                                          const PinholeCamera& camera, int template_size) {
  const std::optional<TemplateWarp> warp =
      template_warp(patch, point_world, current, predicted_pixel, camera, template_size);
  if (!warp) return std::nullopt;
  cv::Mat1f templ;
  cv::remap(patch.pixels, templ, warp->x, warp->y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return templ;
}

namespace {

// The vertex offset of the parabola through (-1, before), (0, at), (1, after), within half a pixel.
double parabola_peak(float before, float at, float after) {
  const double curvature = static_cast<double>(before) - 2.0 * at + after;
  if (!(curvature < 0.0)) return 0.0;
  return std::clamp(0.5 * (static_cast<double>(before) - after) / curvature, -0.5, 0.5);
}

}  // namespace

cv::Mat1f zncc_scores(const cv::Mat1f& region, const cv::Mat1f& templ) {
  const int size = templ.rows;
  const int rows = region.rows - size + 1;
  const int cols = region.cols - size + 1;
  const auto n = static_cast<double>(size) * size;
  // With a zero-mean template the cross term needs no window mean: sum T' I = sum T' (I - mean I).
  const float template_mean = static_cast<float>(cv::mean(templ)[0]);
  cv::Mat1f centred(size, size);
  double template_energy = 0.0;
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) {
      centred(r, c) = templ(r, c) - template_mean;
      template_energy += static_cast<double>(centred(r, c)) * centred(r, c);
    }
  }
  cv::Mat1f scores(rows, cols);
  kernels::correlate(region.ptr<float>(), region.step1(), centred.ptr<float>(), size, rows, cols, scores.ptr<float>(),
                     scores.step1());

  // The windows' sums of (I - sum I / n)^2 = sum I^2 - (sum I)^2 / n, from sums of I and I^2 running down
  // the columns and then along the rows, in double so that the difference keeps its digits on flat windows.
  cv::Mat1f variance(rows, cols);
  std::vector<double> column_sum(region.cols, 0.0), column_squares(region.cols, 0.0);
  const auto add_row = [&](int y, double sign) {
    const float* row = region[y];
    for (int x = 0; x < region.cols; ++x) {
      column_sum[x] += sign * row[x];
      column_squares[x] += sign * static_cast<double>(row[x]) * row[x];
    }
  };
  for (int y = 0; y < size - 1; ++y) add_row(y, 1.0);
  for (int y = 0; y < rows; ++y) {
    add_row(y + size - 1, 1.0);
    double sum = 0.0, squares = 0.0;
    for (int x = 0; x < size - 1; ++x) {
      sum += column_sum[x];
      squares += column_squares[x];
    }
    for (int x = 0; x < cols; ++x) {
      sum += column_sum[x + size - 1];
      squares += column_squares[x + size - 1];
      variance(y, x) = static_cast<float>(std::max(squares - sum * sum / n, 0.0));
      sum -= column_sum[x];
      squares -= column_squares[x];
    }
    add_row(y, -1.0);
  }
  kernels::normalise_scores(scores.ptr<float>(), variance.ptr<float>(), scores.total(),
                            static_cast<float>(template_energy));
  return scores;
}

std::optional<CorrelationPeak> search_template(const cv::Mat& image, const cv::Mat1f& templ, const Eigen::Vector2d& centre,
                                               const Eigen::Matrix2d& s, double chi2, double min_correlation) {
  const int half = templ.cols / 2;
  const Eigen::Matrix2d s_inverse = s.inverse();
  if (!s_inverse.allFinite() || !(s.determinant() > 0.0)) return std::nullopt;
  // Integer template centres inside the gate's bounding box and far enough from the border.
  const Eigen::Vector2d reach = gate_ellipse(centre, s, chi2).half_extent;
  const int x0 = std::max(static_cast<int>(std::ceil(centre.x() - reach.x())), half);
  const int x1 = std::min(static_cast<int>(std::floor(centre.x() + reach.x())), image.cols - 1 - half);
  const int y0 = std::max(static_cast<int>(std::ceil(centre.y() - reach.y())), half);
  const int y1 = std::min(static_cast<int>(std::floor(centre.y() + reach.y())), image.rows - 1 - half);
  if (x0 > x1 || y0 > y1) return std::nullopt;

  cv::Mat1f region;
  image(cv::Rect(x0 - half, y0 - half, x1 - x0 + 2 * half + 1, y1 - y0 + 2 * half + 1)).convertTo(region, CV_32F);
  const cv::Mat1f scores = zncc_scores(region, templ);

  int best_row = -1, best_col = -1;
  float best = -2.0f;
  for (int row = 0; row < scores.rows; ++row) {
    for (int col = 0; col < scores.cols; ++col) {
      const Eigen::Vector2d innovation(x0 + col - centre.x(), y0 + row - centre.y());
      if (scores(row, col) > best && innovation.dot(s_inverse * innovation) < chi2) {
        best = scores(row, col);
        best_row = row;
        best_col = col;
      }
    }
  }
  if (best_row < 0 || !(best >= min_correlation)) return std::nullopt;
  CorrelationPeak peak;
  peak.correlation = best;
  peak.pixel = {x0 + best_col, y0 + best_row};
  if (best_col > 0 && best_col + 1 < scores.cols) {
    peak.pixel.x() += parabola_peak(scores(best_row, best_col - 1), best, scores(best_row, best_col + 1));
  }
  if (best_row > 0 && best_row + 1 < scores.rows) {
    peak.pixel.y() += parabola_peak(scores(best_row - 1, best_col), best, scores(best_row + 1, best_col));
  }
  return peak;
}

PatchMatcher::PatchMatcher(const PinholeCamera& camera, const PatchOptions& options) : camera_(camera), options_(options) {
  options_.validate();
}

void PatchMatcher::add_feature(FeatureId id, const cv::KeyPoint& keypoint, const Eigen::Vector3d& ray_world,
                               const CameraPose& pose, const cv::Mat& image) {
  patches_[id] = store_patch(image, Eigen::Vector2d(keypoint.pt.x, keypoint.pt.y), pose, ray_world, options_.stored_size);
}

std::optional<Eigen::Vector2d> PatchMatcher::find(const SearchRequest& request, const CameraPose& pose,
                                                  const cv::Mat& image) const {
  const auto it = patches_.find(request.id);
  if (it == patches_.end()) return std::nullopt;
  const std::optional<cv::Mat1f> templ =
      predict_template(it->second, request.point_world, pose, request.predicted_pixel, camera_, options_.template_size);
  if (!templ) return std::nullopt;
  cv::Scalar mean, std_dev;
  cv::meanStdDev(*templ, mean, std_dev);
  if (std_dev[0] < options_.min_template_std) return std::nullopt;
  const std::optional<CorrelationPeak> peak = search_template(image, *templ, request.predicted_pixel,
                                                              request.innovation_covariance, request.gate_chi2,
                                                              options_.min_correlation);
  if (!peak) return std::nullopt;
  return peak->pixel;
}

}  // namespace kazeslam::slam
