// The plan: FED schedules, level geometry and kernel sizes against hand-computed values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "kazeslam/scalespace/plan.hpp"

namespace kazeslam::scalespace {
namespace {

TEST(FedSchedule, StepsSumToTheTimeStep) {
  for (double T : {0.1, 0.5, 1.28, 3.7, 20.0, 123.4}) {
    const std::vector<float> taus = fed_step_sizes(T, 0.25);
    const double sum = std::accumulate(taus.begin(), taus.end(), 0.0);
    EXPECT_NEAR(sum, T, 1e-5 * T) << "T = " << T;
  }
}

TEST(FedSchedule, StepCountFollowsTheStabilityBound) {
  // n = ceil(sqrt(3T/tau_max + 1/4) - 1/2): T = 0.25 * n(n+1)/3 is the largest time n steps reach.
  for (int n = 1; n < 40; ++n) {
    const double reach = 0.25 * n * (n + 1) / 3.0;
    EXPECT_EQ(fed_step_sizes(reach, 0.25).size(), static_cast<std::size_t>(n));
    EXPECT_EQ(fed_step_sizes(reach * 1.001, 0.25).size(), static_cast<std::size_t>(n + 1));
  }
}

TEST(FedSchedule, ReorderingIsAPermutationOfTheCosineSteps) {
  std::vector<float> ordered = fed_step_sizes(7.3, 0.25, false);
  std::vector<float> reordered = fed_step_sizes(7.3, 0.25, true);
  EXPECT_NE(ordered, reordered);
  std::sort(ordered.begin(), ordered.end());
  std::sort(reordered.begin(), reordered.end());
  EXPECT_EQ(ordered, reordered);
}

TEST(FedSchedule, FirstStepsMatchTheClosedForm) {
  // n = 3 for T = 1: scale = 3/(0.25*12) = 1, tau_j = 0.125 / cos^2(pi (2j+1)/14).
  const std::vector<float> taus = fed_step_sizes(1.0, 0.25, false);
  ASSERT_EQ(taus.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    const double c = std::cos(M_PI * (2 * j + 1) / 14.0);
    EXPECT_NEAR(taus[j], 0.125 / (c * c), 1e-6);
  }
  EXPECT_TRUE(fed_step_sizes(0.0, 0.25).empty());
}

TEST(Plan, DefaultGeometryAt640x480) {
  const ScaleSpacePlan plan = make_plan({}, 640, 480);
  ASSERT_EQ(plan.level_count(), 16u);
  const int expected_steps[15] = {3, 3, 4, 4, 5, 6, 7, 8, 10, 12, 14, 17, 20, 24, 29};
  int total = 0;
  for (int i = 0; i < 15; ++i) {
    EXPECT_EQ(plan.fed_steps[i].size(), static_cast<std::size_t>(expected_steps[i])) << "transition " << i;
    total += static_cast<int>(plan.fed_steps[i].size());
  }
  EXPECT_EQ(total, 166);
  const int radii[4] = {2, 3, 3, 4};
  for (std::size_t i = 0; i < plan.level_count(); ++i) {
    const LevelGeometry& g = plan.levels[i];
    EXPECT_EQ(g.octave, static_cast<int>(i / 4));
    EXPECT_EQ(g.width, 640 >> g.octave);
    EXPECT_EQ(g.height, 480 >> g.octave);
    EXPECT_NEAR(g.sigma, 1.6 * std::pow(2.0, g.sublevel / 4.0 + g.octave), 1e-5);
    EXPECT_NEAR(g.evolution_time, 0.5 * g.sigma * g.sigma, 1e-5);
    EXPECT_EQ(g.derivative_radius, radii[g.sublevel]);
    EXPECT_EQ(g.border, static_cast<int>(std::lround(10 * std::sqrt(2.0) * radii[g.sublevel])) + 1);
  }
  EXPECT_EQ(plan.base_kernel_size, 9);
  EXPECT_TRUE(plan.starts_octave(4));
  EXPECT_FALSE(plan.starts_octave(5));
}

TEST(Plan, OctavesStopBelow80x40) {
  EXPECT_EQ(make_plan({}, 320, 240).level_count(), 12u);  // 80x60 is the last octave
  EXPECT_EQ(make_plan({}, 159, 500).level_count(), 4u);   // 79 px wide at octave 1
  EXPECT_EQ(make_plan({}, 1, 1).level_count(), 4u);       // octave 0 always exists
  const ScaleSpacePlan odd = make_plan({}, 1001, 333);
  EXPECT_EQ(odd.levels[4].width, 500);
  EXPECT_EQ(odd.levels[4].height, 166);
}

TEST(Plan, GaussianKernelSizes) {
  EXPECT_EQ(gaussian_kernel_size(1.6f), 9);
  EXPECT_EQ(gaussian_kernel_size(1.0f), 5);
  EXPECT_EQ(gaussian_kernel_size(0.1f), 1);
}

TEST(Plan, RejectsInvalidOptionsAndSizes) {
  DetectorOptions nan_sigma;
  nan_sigma.sigma0 = std::nanf("");
  EXPECT_THROW(make_plan(nan_sigma, 64, 64), std::invalid_argument);
  DetectorOptions zero_threshold;
  zero_threshold.threshold = 0.0f;
  EXPECT_THROW(make_plan(zero_threshold, 64, 64), std::invalid_argument);
  DetectorOptions negative_threshold;
  negative_threshold.threshold = -1e-3f;
  EXPECT_THROW(make_plan(negative_threshold, 64, 64), std::invalid_argument);
  DetectorOptions unstable;
  unstable.fed_tau_max = 0.3f;
  EXPECT_THROW(make_plan(unstable, 64, 64), std::invalid_argument);
  EXPECT_THROW(make_plan({}, 0, 10), std::invalid_argument);
  try {
    DetectorOptions bad;
    bad.octaves = 0;
    bad.validate();
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("octaves"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kazeslam::scalespace
