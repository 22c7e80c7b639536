// Each stage of the reference scale space against values computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "kazeslam/scalespace/detector.hpp"
#include "kazeslam/scalespace/stages.hpp"

namespace kazeslam::scalespace {
namespace {

using stages::Border;

TEST(Stages, BorderIndex) {
  EXPECT_EQ(stages::border_index(-1, 5, Border::Replicate), 0);
  EXPECT_EQ(stages::border_index(7, 5, Border::Replicate), 4);
  EXPECT_EQ(stages::border_index(-1, 5, Border::Reflect101), 1);
  EXPECT_EQ(stages::border_index(-2, 5, Border::Reflect101), 2);
  EXPECT_EQ(stages::border_index(5, 5, Border::Reflect101), 3);
  EXPECT_EQ(stages::border_index(9, 5, Border::Reflect101), 1);  // beyond one reflection
  EXPECT_EQ(stages::border_index(-3, 1, Border::Reflect101), 0);
  EXPECT_EQ(stages::border_index(3, 2, Border::Reflect101), 1);  // 0 1 | 0 1 0 1
}

TEST(Stages, GaussianKernelIsNormalisedAndKeepsConstants) {
  const std::vector<float> k = stages::gaussian_kernel(9, 1.6f);
  double sum = 0;
  for (float w : k) sum += w;
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_NEAR(k[3] / k[4], std::exp(-1.0 / (2 * 1.6 * 1.6)), 1e-6);
  const cv::Mat1f flat(13, 17, 0.42f);
  const cv::Mat1f blurred = stages::gaussian_blur(flat, 9, 1.6f);
  EXPECT_LT(cv::norm(blurred - flat, cv::NORM_INF), 1e-6);
}

TEST(Stages, ScharrOfARampIs32TimesItsSlope) {
  cv::Mat1f ramp(8, 9);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp(y, x) = 0.25f * x - 0.5f * y;
  cv::Mat1f dx, dy;
  stages::scharr(ramp, dx, dy);
  for (int y = 1; y < ramp.rows - 1; ++y) {
    for (int x = 1; x < ramp.cols - 1; ++x) {
      EXPECT_NEAR(dx(y, x), 32 * 0.25f, 1e-5);
      EXPECT_NEAR(dy(y, x), 32 * -0.5f, 1e-5);
    }
  }
  EXPECT_EQ(dx(3, 0), 0.0f);  // Reflect101 mirrors the ramp at the border
}

TEST(Stages, ConductivityAtTheContrastFactor) {
  const float k = 0.7f;
  const float at_k = k * k;  // |grad|^2 = k^2
  EXPECT_NEAR(stages::conductivity(at_k, k, Diffusivity::PeronaMalikG1), std::exp(-1.0f), 1e-7);
  EXPECT_NEAR(stages::conductivity(at_k, k, Diffusivity::PeronaMalikG2), 0.5f, 1e-7);
  EXPECT_NEAR(stages::conductivity(at_k, k, Diffusivity::Weickert), 1.0f - std::exp(-3.315f), 1e-7);
  EXPECT_NEAR(stages::conductivity(at_k, k, Diffusivity::Charbonnier), 1.0f / std::sqrt(2.0f), 1e-7);
  for (Diffusivity d : {Diffusivity::PeronaMalikG1, Diffusivity::PeronaMalikG2, Diffusivity::Weickert,
                        Diffusivity::Charbonnier}) {
    EXPECT_EQ(stages::conductivity(0.0f, k, d), 1.0f) << to_string(d);  // flat regions diffuse fully
  }
}

TEST(Stages, ContrastFromHistogram) {
  // 10 background pixels, then 1..5 pixels in bins 1..5: 15 foreground; 70% -> 10.5 -> 10 pixels,
  // reached after bins 1..4 (1+2+3+4), so the answer is bin 5 of 10: max * 5/10.
  const std::vector<long> histogram{10, 1, 2, 3, 4, 5, 0, 0, 0, 0};
  EXPECT_FLOAT_EQ(stages::contrast_from_histogram(histogram, 2.0f, 0.7f), 1.0f);
  EXPECT_FLOAT_EQ(stages::contrast_from_histogram(histogram, 0.0f, 0.7f), stages::kFlatImageContrast);
  EXPECT_FLOAT_EQ(stages::contrast_factor(cv::Mat1f(20, 20, 0.5f), 0.7f, 300), stages::kFlatImageContrast);
}

TEST(Stages, FedStepByHand) {
  // A unit spike, c = 1, tau = 0.25: the centre loses 0.125 * 4 * 2 = 1, each neighbour gains 0.25.
  cv::Mat1f L = cv::Mat1f::zeros(3, 3);
  L(1, 1) = 1.0f;
  stages::fed_step(L, cv::Mat1f(3, 3, 1.0f), 0.25f);
  EXPECT_FLOAT_EQ(L(1, 1), 0.0f);
  EXPECT_FLOAT_EQ(L(0, 1), 0.25f);
  EXPECT_FLOAT_EQ(L(1, 0), 0.25f);
  EXPECT_FLOAT_EQ(L(0, 0), 0.0f);
}

TEST(Stages, FedStepConservesMassWithNoFluxBorder) {
  cv::Mat1f L(11, 13);
  cv::randu(L, 0.0f, 1.0f);
  cv::Mat1f c(11, 13);
  cv::randu(c, 0.1f, 1.0f);
  const double before = cv::sum(L)[0];
  for (int i = 0; i < 5; ++i) stages::fed_step(L, c, 0.2f);
  EXPECT_NEAR(cv::sum(L)[0], before, 1e-4);
}

TEST(Stages, AreaResize) {
  cv::Mat1f in(4, 4);
  for (int i = 0; i < 16; ++i) in(i / 4, i % 4) = static_cast<float>(i);
  const cv::Mat1f half = stages::area_resize(in, 2, 2);
  EXPECT_FLOAT_EQ(half(0, 0), (0 + 1 + 4 + 5) / 4.0f);
  EXPECT_FLOAT_EQ(half(1, 1), (10 + 11 + 14 + 15) / 4.0f);
  // 5 -> 2 along x: output 0 covers inputs 0, 1 and half of 2.
  cv::Mat1f row(1, 5);
  for (int i = 0; i < 5; ++i) row(0, i) = static_cast<float>(i);
  EXPECT_NEAR(stages::area_resize(row, 2, 1)(0, 0), (0 + 1 + 0.5 * 2) / 2.5, 1e-6);
}

TEST(Stages, HessianDeterminantOfAQuadratic) {
  // L = a x^2 + b y^2 + c x y: the AKAZE derivatives are exact on quadratics away from the border,
  // so det = (2a * 2b - c^2) s^4.
  const float a = 0.003f, b = -0.002f, c = 0.001f;
  cv::Mat1f L(40, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) L(y, x) = a * (x - 20) * (x - 20) + b * (y - 20) * (y - 20) + c * (x - 20) * (y - 20);
  for (int s : {1, 2, 3, 4}) {
    const cv::Mat1f det = stages::hessian_response(L, s);
    const float expected = (4 * a * b - c * c) * static_cast<float>(s * s * s * s);
    for (int y = 2 * s; y < 40 - 2 * s; ++y)
      for (int x = 2 * s; x < 40 - 2 * s; ++x) ASSERT_NEAR(det(y, x), expected, 1e-6f * s * s * s * s) << s;
  }
}

// Bright Gaussian blobs of two sizes on a dark background: each is found at its centre, and the larger
// blob on a coarser level.
TEST(Stages, BlobsAreFoundAtTheirCentresAndScales) {
  cv::Mat1f image(200, 300, 0.1f);
  const auto add_blob = [&](float cx, float cy, float sigma) {
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x)
        image(y, x) += 0.8f * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * sigma * sigma));
  };
  add_blob(80.0f, 100.0f, 3.0f);
  add_blob(210.0f, 100.0f, 9.0f);
  DetectorOptions options;
  options.border_margin = 0.0f;
  Detector detector(options, BackendKind::Reference, 1);
  const Keypoints keypoints = detector.detect(image);
  const auto strongest_near = [&](float x, float y) {
    const Keypoint* best = nullptr;
    for (const Keypoint& kp : keypoints) {
      if (std::hypot(kp.x - x, kp.y - y) < 2.0f && (!best || kp.response > best->response)) best = &kp;
    }
    return best;
  };
  const Keypoint* small = strongest_near(80.0f, 100.0f);
  const Keypoint* large = strongest_near(210.0f, 100.0f);
  ASSERT_NE(small, nullptr);
  ASSERT_NE(large, nullptr);
  EXPECT_NEAR(small->x, 80.0f, 0.5f);
  EXPECT_NEAR(small->y, 100.0f, 0.5f);
  EXPECT_NEAR(large->x, 210.0f, 0.5f);
  EXPECT_NEAR(large->y, 100.0f, 0.5f);
  EXPECT_GT(large->level, small->level);
  EXPECT_GE(large->size, 1.5f * small->size);  // blob sigmas 3 and 9; the levels are an octave apart
}

}  // namespace
}  // namespace kazeslam::scalespace
