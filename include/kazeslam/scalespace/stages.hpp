// The stages of the AKAZE nonlinear scale space as plain scalar functions that read like the equations
// (../shared/docs/reference.md section 1). They define the reference backend and are the ground truth
// the faster backends are tested against.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "kazeslam/scalespace/options.hpp"

namespace kazeslam::scalespace::stages {

enum class Border {
  Replicate,   // aaa|abcd|ddd
  Reflect101,  // cb|abcd|cb (OpenCV's BORDER_DEFAULT)
};

// Index of the pixel that stands for coordinate i in a line of n pixels under the border rule.
inline int border_index(int i, int n, Border border) {
  if (i >= 0 && i < n) return i;
  if (n == 1) return 0;
  if (border == Border::Replicate) return i < 0 ? 0 : n - 1;
  // One reflection covers every kernel narrower than the image; only tiny images need the general case.
  if (i > -n && i < 2 * n - 1) return i < 0 ? -i : 2 * n - 2 - i;
  const int period = 2 * n - 2;
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - i;
}

// Separable correlation: out(x,y) = sum_ij kx[i] ky[j] in(x + i - rx, y + j - ry), with rx, ry the
// kernel radii (odd-sized kernels).
cv::Mat1f separable_filter(const cv::Mat1f& in, const std::vector<float>& kx, const std::vector<float>& ky,
                           Border border);

// Gaussian blur with the odd kernel size `ksize`, weights exp(-d^2 / (2 sigma^2)) normalised to sum 1.
std::vector<float> gaussian_kernel(int ksize, float sigma);
cv::Mat1f gaussian_blur(const cv::Mat1f& in, int ksize, float sigma);

constexpr float kFlatImageContrast = 0.03f;

// Unnormalised 3x3 Scharr derivatives (weights 3, 10, 3), Reflect101 border.
void scharr(const cv::Mat1f& in, cv::Mat1f& dx, cv::Mat1f& dy);

// The contrast factor k: the gradient magnitude (Scharr of the sigma-1 Gaussian of `image`, interior
// pixels only) below which `percentile` of the non-background pixels lie, in a histogram of `bins` bins
// over [0, max]; bin = int(|g| * (bins-1) / max), bin 0 is background. 0.03 for a flat image.
float contrast_factor(const cv::Mat1f& image, float percentile, int bins);

// The last step of contrast_factor: the percentile of a magnitude histogram whose bin 0 is background.
float contrast_from_histogram(const std::vector<long>& histogram, float max_magnitude, float percentile);
inline int magnitude_bin(float magnitude, float max_magnitude, int bins) {
  return static_cast<int>(magnitude * (static_cast<float>(bins - 1) / max_magnitude));
}

// c = g(|grad|) for the given diffusivity and contrast factor k.
float conductivity(float gradient_squared, float k, Diffusivity diffusivity);
cv::Mat1f conductivity(const cv::Mat1f& dx, const cv::Mat1f& dy, float k, Diffusivity diffusivity);

// One explicit step of the flux form: L += tau/2 * sum over the 4 neighbours j of (c_i + c_j) (L_j - L_i),
// no flux across the image border.
void fed_step(cv::Mat1f& L, const cv::Mat1f& c, float tau);

// Area-average resampling to width x height (OpenCV's INTER_AREA; a 2x2 mean for exact halving).
cv::Mat1f area_resize(const cv::Mat1f& in, int width, int height);

// The input pixels covering each output pixel of an area resampling along one axis, with their weights.
struct AreaTap {
  int source;
  float weight;
};
std::vector<std::vector<AreaTap>> area_taps(int in_size, int out_size);

// The AKAZE derivative kernels of radius s (size 2s+1), Reflect101 border:
// smoothing [1, 0.., 10/3, .., 0, 1] / (2s (10/3 + 2)), difference [-1, 0, .., 0, +1].
std::vector<float> derivative_smoothing_kernel(int s);
std::vector<float> derivative_difference_kernel(int s);

// det = (Lxx Lyy - Lxy^2) s^4 with Lxx = Dx(Dx(L)), Lxy = Dy(Dx(L)), Lyy = Dy(Dy(L)).
cv::Mat1f hessian_response(const cv::Mat1f& smoothed, int s);

// The offset from (x, y) to the peak of the quadratic fitted to det by central differences on its 3x3
// neighbourhood (one Newton step), (0, 0) where the fit is degenerate: the sub-pixel refinement of a
// candidate. (x, y) must have all 8 neighbours inside det.
cv::Point2f subpixel_offset(const cv::Mat1f& det, int x, int y);

}  // namespace kazeslam::scalespace::stages
