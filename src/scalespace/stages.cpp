#include "kazeslam/scalespace/stages.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace kazeslam::scalespace::stages {

cv::Mat1f separable_filter(const cv::Mat1f& in, const std::vector<float>& kx, const std::vector<float>& ky,
                           Border border) {
  const int rx = static_cast<int>(kx.size()) / 2;
  const int ry = static_cast<int>(ky.size()) / 2;
  cv::Mat1f rows(in.size());
  for (int y = 0; y < in.rows; ++y) {
    for (int x = 0; x < in.cols; ++x) {
      float sum = 0.0f;
      for (int i = 0; i < static_cast<int>(kx.size()); ++i) {
        sum += kx[i] * in(y, border_index(x + i - rx, in.cols, border));
      }
      rows(y, x) = sum;
    }
  }
  cv::Mat1f out(in.size());
  for (int y = 0; y < in.rows; ++y) {
    for (int x = 0; x < in.cols; ++x) {
      float sum = 0.0f;
      for (int j = 0; j < static_cast<int>(ky.size()); ++j) {
        sum += ky[j] * rows(border_index(y + j - ry, in.rows, border), x);
      }
      out(y, x) = sum;
    }
  }
  return out;
}

std::vector<float> gaussian_kernel(int ksize, float sigma) {
  std::vector<float> kernel(ksize);
  const double center = (ksize - 1) / 2.0;
  double sum = 0.0;
  for (int i = 0; i < ksize; ++i) {
    const double d = i - center;
    sum += kernel[i] = static_cast<float>(std::exp(-d * d / (2.0 * sigma * sigma)));
  }
  for (float& w : kernel) w = static_cast<float>(w / sum);
  return kernel;
}

cv::Mat1f gaussian_blur(const cv::Mat1f& in, int ksize, float sigma) {
  const std::vector<float> kernel = gaussian_kernel(ksize, sigma);
  return separable_filter(in, kernel, kernel, Border::Replicate);
}

void scharr(const cv::Mat1f& in, cv::Mat1f& dx, cv::Mat1f& dy) {
  const std::vector<float> smooth{3.0f, 10.0f, 3.0f};
  const std::vector<float> diff{-1.0f, 0.0f, 1.0f};
  dx = separable_filter(in, diff, smooth, Border::Reflect101);
  dy = separable_filter(in, smooth, diff, Border::Reflect101);
}

float contrast_factor(const cv::Mat1f& image, float percentile, int bins) {
  cv::Mat1f dx, dy;
  scharr(gaussian_blur(image, 5, 1.0f), dx, dy);

  std::vector<float> magnitudes;
  float max_magnitude = 0.0f;
  for (int y = 1; y < image.rows - 1; ++y) {
    for (int x = 1; x < image.cols - 1; ++x) {
      const float m = std::sqrt(dx(y, x) * dx(y, x) + dy(y, x) * dy(y, x));
      magnitudes.push_back(m);
      max_magnitude = std::max(max_magnitude, m);
    }
  }
  if (max_magnitude == 0.0f) return kFlatImageContrast;

  std::vector<long> histogram(bins, 0);
  for (float m : magnitudes) ++histogram[magnitude_bin(m, max_magnitude, bins)];
  return contrast_from_histogram(histogram, max_magnitude, percentile);
}

float contrast_from_histogram(const std::vector<long>& histogram, float max_magnitude, float percentile) {
  if (max_magnitude == 0.0f) return kFlatImageContrast;
  long total = 0;
  for (long count : histogram) total += count;
  const long foreground = total - histogram[0];
  const long wanted = static_cast<long>(static_cast<double>(foreground) * percentile);
  const int bins = static_cast<int>(histogram.size());
  long counted = 0;
  for (int bin = 1; bin < bins; ++bin) {
    if (counted >= wanted) return max_magnitude * static_cast<float>(bin) / static_cast<float>(bins);
    counted += histogram[bin];
  }
  return kFlatImageContrast;
}

float conductivity(float gradient_squared, float k, Diffusivity diffusivity) {
  const float ratio = gradient_squared / (k * k);
  switch (diffusivity) {
    case Diffusivity::PeronaMalikG1: return std::exp(-ratio);
    case Diffusivity::PeronaMalikG2: return 1.0f / (1.0f + ratio);
    case Diffusivity::Weickert: return 1.0f - std::exp(-3.315f / (ratio * ratio * ratio * ratio));
    case Diffusivity::Charbonnier: return 1.0f / std::sqrt(1.0f + ratio);
  }
  throw std::invalid_argument("unknown diffusivity");
}

cv::Mat1f conductivity(const cv::Mat1f& dx, const cv::Mat1f& dy, float k, Diffusivity diffusivity) {
  cv::Mat1f c(dx.size());
  for (int y = 0; y < dx.rows; ++y) {
    for (int x = 0; x < dx.cols; ++x) {
      c(y, x) = conductivity(dx(y, x) * dx(y, x) + dy(y, x) * dy(y, x), k, diffusivity);
    }
  }
  return c;
}

void fed_step(cv::Mat1f& L, const cv::Mat1f& c, float tau) {
  const cv::Mat1f old = L.clone();
  const float half_tau = 0.5f * tau;
  const int offsets[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int y = 0; y < L.rows; ++y) {
    for (int x = 0; x < L.cols; ++x) {
      float flux = 0.0f;
      for (const auto& [ox, oy] : offsets) {
        const int nx = x + ox;
        const int ny = y + oy;
        if (nx < 0 || ny < 0 || nx >= L.cols || ny >= L.rows) continue;  // no flux across the border
        flux += (c(y, x) + c(ny, nx)) * (old(ny, nx) - old(y, x));
      }
      L(y, x) = old(y, x) + half_tau * flux;
    }
  }
}

std::vector<std::vector<AreaTap>> area_taps(int in_size, int out_size) {
  const double scale = static_cast<double>(in_size) / out_size;
  std::vector<std::vector<AreaTap>> taps(out_size);
  for (int o = 0; o < out_size; ++o) {
    const double begin = o * scale;
    const double end = std::min<double>(in_size, begin + scale);
    for (int s = static_cast<int>(std::floor(begin)); s < end; ++s) {
      const double covered = std::min<double>(end, s + 1) - std::max<double>(begin, s);
      if (covered > 1e-9) taps[o].push_back({s, static_cast<float>(covered / scale)});
    }
  }
  return taps;
}

cv::Mat1f area_resize(const cv::Mat1f& in, int width, int height) {
  const auto x_taps = area_taps(in.cols, width);
  const auto y_taps = area_taps(in.rows, height);
  cv::Mat1f out(height, width);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float sum = 0.0f;
      for (const AreaTap& ty : y_taps[y]) {
        for (const AreaTap& tx : x_taps[x]) sum += ty.weight * tx.weight * in(ty.source, tx.source);
      }
      out(y, x) = sum;
    }
  }
  return out;
}

std::vector<float> derivative_smoothing_kernel(int s) {
  constexpr float kCentreWeight = 10.0f / 3.0f;
  const float norm = 1.0f / (2.0f * static_cast<float>(s) * (kCentreWeight + 2.0f));
  std::vector<float> kernel(2 * s + 1, 0.0f);
  kernel.front() = norm;
  kernel[s] = kCentreWeight * norm;
  kernel.back() = norm;
  return kernel;
}

std::vector<float> derivative_difference_kernel(int s) {
  std::vector<float> kernel(2 * s + 1, 0.0f);
  kernel.front() = -1.0f;
  kernel.back() = 1.0f;
  return kernel;
}

cv::Mat1f hessian_response(const cv::Mat1f& smoothed, int s) {
  const std::vector<float> smooth = derivative_smoothing_kernel(s);
  const std::vector<float> diff = derivative_difference_kernel(s);
  const auto d_dx = [&](const cv::Mat1f& m) { return separable_filter(m, diff, smooth, Border::Reflect101); };
  const auto d_dy = [&](const cv::Mat1f& m) { return separable_filter(m, smooth, diff, Border::Reflect101); };
  const cv::Mat1f Lx = d_dx(smoothed);
  const cv::Mat1f Ly = d_dy(smoothed);
  const cv::Mat1f Lxx = d_dx(Lx);
  const cv::Mat1f Lxy = d_dy(Lx);
  const cv::Mat1f Lyy = d_dy(Ly);
  const float s4 = static_cast<float>(s) * static_cast<float>(s) * static_cast<float>(s) * static_cast<float>(s);
  cv::Mat1f det(smoothed.size());
  for (int y = 0; y < det.rows; ++y) {
    for (int x = 0; x < det.cols; ++x) {
      det(y, x) = (Lxx(y, x) * Lyy(y, x) - Lxy(y, x) * Lxy(y, x)) * s4;
    }
  }
  return det;
}

cv::Point2f subpixel_offset(const cv::Mat1f& det, int x, int y) {
  const float gx = 0.5f * (det(y, x + 1) - det(y, x - 1));
  const float gy = 0.5f * (det(y + 1, x) - det(y - 1, x));
  const float hxx = det(y, x + 1) + det(y, x - 1) - 2.0f * det(y, x);
  const float hyy = det(y + 1, x) + det(y - 1, x) - 2.0f * det(y, x);
  const float hxy = 0.25f * (det(y + 1, x + 1) + det(y - 1, x - 1) - det(y - 1, x + 1) - det(y + 1, x - 1));
  const float determinant = hxx * hyy - hxy * hxy;
  if (determinant == 0.0f) return {0.0f, 0.0f};
  return {(-gx * hyy + gy * hxy) / determinant, (-gy * hxx + gx * hxy) / determinant};
}

}  // namespace kazeslam::scalespace::stages
