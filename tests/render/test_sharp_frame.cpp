// Sharp frames (no exposure, no noise) put texture corners and box edges where the projection says.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "kazeslam/render/camera.hpp"
#include "kazeslam/render/renderer.hpp"
#include "render/render_fixtures.hpp"

namespace kazeslam::render {
namespace {

using test::kBright;
using test::kDark;

constexpr double kTexel = 0.01;  // m
constexpr double kWallZ = 3.0;
constexpr int kQuadrantSize = 64;  // texels; X-corners every 64 texels in both directions
// The X-corner of texel (32, 32) at world (0.05, 0.03) on the wall z = 3 (u = x, v = y on faces normal to z).
const Eigen::Vector2d kCornerOrigin(0.05, 0.03);

Scene checker_room() {
  const Eigen::Vector2d offset = Eigen::Vector2d::Constant(kQuadrantSize / 2) - kCornerOrigin / kTexel;
  std::vector<Texture> textures;
  textures.push_back(test::quadrant_texture(kQuadrantSize));
  return Scene(std::move(textures),
               test::uniform_box({Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, kWallZ)},
                                 test::material(0, kTexel, offset)),
               {});
}

struct CornerErrors {
  int corners = 0;
  double worst_px = 0.0;
};

// Every X-corner that projects well inside the image, located by cv::cornerSubPix from a start 1 px away.
CornerErrors locate_corners(const io::Calibration& calibration, const eval::StampedPose& pose) {
  const Scene scene = checker_room();
  const CameraModel camera(calibration);
  const FrameRenderer renderer(scene, camera);
  const cv::Mat1f image = renderer.render_sharp(pose);
  const Eigen::Matrix3d world_to_camera = pose.orientation.toRotationMatrix().transpose();
  constexpr double kMargin = 12.0;
  CornerErrors errors;
  const double spacing = kQuadrantSize * kTexel;
  for (int i = -6; i <= 6; ++i) {
    for (int j = -6; j <= 6; ++j) {
      const Eigen::Vector3d corner(kCornerOrigin.x() + i * spacing, kCornerOrigin.y() + j * spacing, kWallZ);
      const Eigen::Vector2d expected = camera.project(world_to_camera * (corner - pose.position));
      if (expected.x() < kMargin || expected.y() < kMargin || expected.x() > calibration.width - 1 - kMargin ||
          expected.y() > calibration.height - 1 - kMargin) {
        continue;
      }
      std::vector<cv::Point2f> found = {
          cv::Point2f(static_cast<float>(expected.x() + 0.8), static_cast<float>(expected.y() - 0.6))};
      cv::cornerSubPix(image, found, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 100, 1e-4));
      const double error = std::hypot(found[0].x - expected.x(), found[0].y - expected.y());
      errors.worst_px = std::max(errors.worst_px, error);
      ++errors.corners;
    }
  }
  return errors;
}

TEST(SharpFrame, TextureCornersLieAtTheirProjection) {
  const CornerErrors errors =
      locate_corners(test::pinhole(320, 240, 300.0), test::pose_at(0.0, {0.1, -0.05, 0.2}, test::tilted(3, -4, 2)));
  EXPECT_GE(errors.corners, 6);
  EXPECT_LT(errors.worst_px, 0.5);
}

TEST(SharpFrame, TextureCornersLieAtTheirDistortedProjection) {
  // fr1's strong radial distortion: corners near the image border move by several pixels.
  const CornerErrors errors = locate_corners(resized_calibration(io::calibration_preset("fr1"), 320, 240),
                                             test::pose_at(0.0, {-0.2, 0.1, 0.0}, test::tilted(-2, 3, -5)));
  EXPECT_GE(errors.corners, 6);
  EXPECT_LT(errors.worst_px, 0.5);
}

// The image coordinate where `profile` crosses the level halfway between dark and bright, scanning from
// `begin` in steps of `step` (+1 or -1), linearly interpolated between the two samples around it.
double half_level_crossing(const std::vector<float>& profile, int begin, int step) {
  const float half = 0.5f * (kDark + kBright);
  for (int i = begin + step; i >= 0 && i < static_cast<int>(profile.size()); i += step) {
    const float before = profile[static_cast<std::size_t>(i - step)];
    const float after = profile[static_cast<std::size_t>(i)];
    if ((before - half) * (after - half) <= 0.0f && before != after) {
      return (i - step) + step * (half - before) / (after - before);
    }
  }
  return -1.0;
}

TEST(SharpFrame, BoxEdgesLieAtTheirProjection) {
  std::vector<Texture> textures;
  textures.push_back(test::constant_texture(kDark));
  textures.push_back(test::constant_texture(kBright));
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.31, -0.18, 2.0), Eigen::Vector3d(0.27, 0.22, 2.6));
  const Scene scene(
      std::move(textures),
      test::uniform_box({Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)}, test::material(0, kTexel)),
      {test::uniform_box(box, test::material(1, kTexel))});
  const io::Calibration calibration = test::pinhole(320, 240, 300.0);
  const CameraModel camera(calibration);
  const cv::Mat1f image = FrameRenderer(scene, camera).render_sharp(test::pose_at(0.0, Eigen::Vector3d::Zero()));

  const double left = calibration.fx * box.min().x() / box.min().z() + calibration.cx;
  const double right = calibration.fx * box.max().x() / box.min().z() + calibration.cx;
  const double top = calibration.fy * box.min().y() / box.min().z() + calibration.cy;
  const double bottom = calibration.fy * box.max().y() / box.min().z() + calibration.cy;
  // Edge pixels average 16 rays, so an edge is placed to within about 1/8 pixel.
  constexpr double kTolerance = 0.25;
  for (int row : {100, 121, 140}) {
    const std::vector<float> profile(image[row], image[row] + image.cols);
    EXPECT_NEAR(half_level_crossing(profile, 0, 1), left, kTolerance) << "row " << row;
    EXPECT_NEAR(half_level_crossing(profile, image.cols - 1, -1), right, kTolerance) << "row " << row;
  }
  for (int column : {130, 160, 190}) {
    std::vector<float> profile;
    for (int row = 0; row < image.rows; ++row) profile.push_back(image(row, column));
    EXPECT_NEAR(half_level_crossing(profile, 0, 1), top, kTolerance) << "column " << column;
    EXPECT_NEAR(half_level_crossing(profile, image.rows - 1, -1), bottom, kTolerance) << "column " << column;
  }
}

TEST(Scene, TraceFindsTheNearestSurface) {
  std::vector<Texture> textures;
  textures.push_back(test::constant_texture(kDark));
  textures.push_back(test::constant_texture(kBright));
  const Scene scene(
      std::move(textures),
      test::uniform_box({Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)}, test::material(0, kTexel)),
      {test::uniform_box({Eigen::Vector3d(-1, -1, 2), Eigen::Vector3d(1, 1, 3)}, test::material(1, kTexel))});
  const auto trace = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
    return scene.trace({origin, direction, Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector3d(0, 1e-3, 0)});
  };
  const SurfaceSample box_front = trace(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(box_front.surface, 6 + 4);  // furniture box 0, face 4: normal to z, minimum side
  EXPECT_DOUBLE_EQ(box_front.t, 1.0);
  EXPECT_FLOAT_EQ(box_front.value, kBright);
  const SurfaceSample floor_hit = trace(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(floor_hit.surface, 4);  // room face normal to z, minimum side
  EXPECT_DOUBLE_EQ(floor_hit.t, 5.0);
  const SurfaceSample wall = trace(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));  // along an axis
  EXPECT_EQ(wall.surface, 1);
  EXPECT_FLOAT_EQ(wall.value, kDark);
  // From inside the box its faces are invisible: the ray reaches the room.
  EXPECT_EQ(trace(Eigen::Vector3d(0, 0, 2.5), Eigen::Vector3d(0, 0, 1)).surface, 5);
}

}  // namespace
}  // namespace kazeslam::render
