// Motion blur: the smear of an edge grows with the exposure and with the camera's speed, by the amount
// the image motion predicts.
#include <gtest/gtest.h>

#include "kazeslam/render/camera.hpp"
#include "kazeslam/render/renderer.hpp"
#include "render/render_fixtures.hpp"

namespace kazeslam::render {
namespace {

using test::kBright;
using test::kDark;

constexpr double kTexel = 0.01;
constexpr double kFocal = 200.0;

// A wall at z = 3 with vertical edges every 0.64 m, one of them (dark to bright) at x = 0.
Scene striped_room() {
  std::vector<Texture> textures;
  textures.push_back(test::vertical_edge_texture(64));
  return Scene(std::move(textures),
               test::uniform_box({Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 3)},
                                 test::material(0, kTexel, Eigen::Vector2d(32.0, 0.0))),
               {});
}

// The camera at the origin turning about its y axis at `rate` rad/s, facing the wall at t = 0.5 s.
eval::Trajectory turning(double rate) {
  const auto yaw = [](double angle) { return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY())); };
  return {test::pose_at(0.0, Eigen::Vector3d::Zero(), yaw(-0.5 * rate)),
          test::pose_at(1.0, Eigen::Vector3d::Zero(), yaw(0.5 * rate))};
}

struct Smear {
  double width_px = 0.0;  // 10 % to 90 % rise of the edge, pixels
  RenderedFrame frame;
};

Smear smear_of(double rate, double exposure_s) {
  const Scene scene = striped_room();
  const CameraModel camera(test::pinhole(160, 120, kFocal));
  ExposureSettings settings;
  settings.exposure_s = exposure_s;
  Smear smear;
  smear.frame = FrameRenderer(scene, camera).render(turning(rate), 0.5, settings);
  // The mean profile of the middle rows, around the edge at the principal point.
  std::vector<double> profile(static_cast<std::size_t>(camera.width()), 0.0);
  for (int row = 50; row < 70; ++row) {
    for (int column = 0; column < camera.width(); ++column) profile[column] += smear.frame.image(row, column) / 20.0;
  }
  const auto crossing = [&](double fraction) {
    const double level = kDark + fraction * (kBright - kDark);
    for (std::size_t i = 56; i < 106; ++i) {
      if (profile[i] < level && profile[i + 1] >= level) {
        return i + (level - profile[i]) / (profile[i + 1] - profile[i]);
      }
    }
    ADD_FAILURE() << "the edge profile does not cross " << level;
    return 0.0;
  };
  smear.width_px = crossing(0.9) - crossing(0.1);
  return smear;
}

TEST(MotionBlur, EdgeSmearGrowsWithExposureAsPredicted) {
  constexpr double kRate = 1.0;  // rad/s: 200 px/s at the principal point
  const double sharp_width = smear_of(kRate, 0.0).width_px;
  EXPECT_LT(sharp_width, 2.0);
  double previous = sharp_width;
  for (double exposure : {0.01, 0.02, 0.04}) {
    const Smear smear = smear_of(kRate, exposure);
    const double blur_length = kFocal * kRate * exposure;
    EXPECT_GT(smear.width_px, previous) << "exposure " << exposure;
    // A box of the blur length rises 10-90 % over 0.8 of it; the sharp edge's own width widens that by
    // less than its whole width.
    EXPECT_GT(smear.width_px, 0.75 * blur_length) << "exposure " << exposure;
    EXPECT_LT(smear.width_px, 0.8 * blur_length + sharp_width) << "exposure " << exposure;
    // The estimated image motion: the principal point's, up to 1 + x^2 = 1.15 times more at the image's
    // left and right sides (x the normalised coordinate there); the sub-frame count follows it.
    EXPECT_GE(smear.frame.blur_px, blur_length) << "exposure " << exposure;
    EXPECT_LE(smear.frame.blur_px, 1.2 * blur_length) << "exposure " << exposure;
    EXPECT_GE(smear.frame.subframes, static_cast<int>(blur_length)) << "exposure " << exposure;
    previous = smear.width_px;
  }
}

TEST(MotionBlur, EdgeSmearGrowsWithCameraSpeed) {
  const Smear slow = smear_of(1.0, 0.02);
  const Smear fast = smear_of(2.0, 0.02);
  EXPECT_GT(fast.width_px, slow.width_px + 2.0);
  // Twice the speed for the same exposure smears as far as the same speed for twice the exposure.
  EXPECT_NEAR(fast.width_px, smear_of(1.0, 0.04).width_px, 0.3);
}

}  // namespace
}  // namespace kazeslam::render
