// The camera model (undistortion, ray differentials, resizing) and texture filtering.
#include <gtest/gtest.h>

#include "kazeslam/render/camera.hpp"
#include "kazeslam/render/texture.hpp"
#include "render/render_fixtures.hpp"
#include "support/test_data.hpp"

namespace kazeslam::render {
namespace {

TEST(CameraModel, RaysProjectBackOntoTheirPixelsWithTumDistortion) {
  const CameraModel camera(io::calibration_preset("fr1"));
  for (const auto& [column, row] : {std::pair{0, 0}, {639, 0}, {0, 479}, {639, 479}, {320, 240}, {17, 301}}) {
    const Eigen::Vector2d pixel = camera.project(camera.ray(column, row).direction);
    EXPECT_NEAR(pixel.x(), column, 1e-6) << "pixel " << column << "," << row;
    EXPECT_NEAR(pixel.y(), row, 1e-6) << "pixel " << column << "," << row;
  }
}

TEST(CameraModel, RayDifferentialsMatchNeighbouringRays) {
  const CameraModel camera(io::calibration_preset("fr1"));
  for (const auto& [column, row] : {std::pair{1, 1}, {600, 40}, {320, 240}, {100, 450}}) {
    const Eigen::Vector3d central_x =
        (camera.ray(column + 1, row).direction - camera.ray(column - 1, row).direction) / 2;
    const Eigen::Vector3d central_y =
        (camera.ray(column, row + 1).direction - camera.ray(column, row - 1).direction) / 2;
    EXPECT_LT((camera.ray(column, row).d_dx - central_x).norm(), 1e-3 * central_x.norm());
    EXPECT_LT((camera.ray(column, row).d_dy - central_y).norm(), 1e-3 * central_y.norm());
  }
}

TEST(CameraModel, ResizedCalibrationSeesTheSamePointAtTheScaledPixel) {
  const io::Calibration full = io::calibration_preset("fr1");
  const io::Calibration half = resized_calibration(full, 320, 240);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  EXPECT_EQ(half.k3, full.k3);
  const Eigen::Vector3d point(0.3, -0.2, 1.7);
  const Eigen::Vector2d in_full = CameraModel(full).project(point);
  const Eigen::Vector2d in_half = CameraModel(half).project(point);
  // Pixel centres at integer coordinates: the image edge -0.5 maps onto itself.
  EXPECT_NEAR(in_half.x(), (in_full.x() + 0.5) / 2 - 0.5, 1e-9);
  EXPECT_NEAR(in_half.y(), (in_full.y() + 0.5) / 2 - 0.5, 1e-9);
  EXPECT_EQ(resized_calibration(full, 640, 480), full);
}

TEST(CameraModel, RejectsInvalidCalibrations) {
  io::Calibration no_focal = test::pinhole(32, 24, 30.0);
  no_focal.fx = 0.0;
  EXPECT_THROW(CameraModel{no_focal}, std::invalid_argument);
  io::Calibration folding = test::pinhole(320, 240, 100.0);
  folding.k1 = -2.0;  // the radial factor turns back inside the image
  EXPECT_THROW(CameraModel{folding}, std::invalid_argument);
}

TEST(Texture, MirroredTilingRepeatsWithoutSeams) {
  cv::Mat1b ramp(4, 8);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 8; ++x) ramp(y, x) = static_cast<std::uint8_t>(20 * x + 2 * y);
  }
  const Texture texture(ramp);
  const auto at = [&](double u, double v) { return texture.sample({u, v}, {1e-3, 0.0}, {0.0, 1e-3}); };
  EXPECT_FLOAT_EQ(at(2.5, 1.5), 42.0f);    // texel centre
  EXPECT_FLOAT_EQ(at(3.0, 1.5), 52.0f);    // between two texels
  EXPECT_FLOAT_EQ(at(8.0, 1.5), 142.0f);   // the border repeats the last column: no step
  EXPECT_FLOAT_EQ(at(13.5, 1.5), 42.0f);   // mirrored copy: texel 2 again
  EXPECT_FLOAT_EQ(at(18.5, 1.5), 42.0f);   // next period
  EXPECT_FLOAT_EQ(at(-13.5, 1.5), 42.0f);  // negative coordinates
  EXPECT_FLOAT_EQ(at(2.5, -0.5), 40.0f);   // rows mirror too: row 0 again
  EXPECT_FLOAT_EQ(at(2.5, 4.5), 46.0f);    // row 3 again
}

TEST(Texture, LargeFootprintsAverageFineDetail) {
  cv::Mat1b stripes(64, 64);
  for (int x = 0; x < 64; ++x) stripes.col(x).setTo(x % 2 == 0 ? 0 : 200);
  const Texture texture(stripes);
  // One pixel covering 8 texels each way sees the mean, wherever it falls.
  for (double u : {10.0, 10.5, 33.25}) {
    EXPECT_NEAR(texture.sample({u, 20.0}, {8.0, 0.0}, {0.0, 8.0}), 100.0, 1.0) << "u " << u;
  }
  // Seen at a grazing angle (8 texels across the stripes, 1 along them) the anisotropic taps still average.
  EXPECT_NEAR(texture.sample({10.0, 20.0}, {8.0, 0.0}, {0.0, 1.0}), 100.0, 15.0);
  // A footprint of one texel keeps the stripes.
  EXPECT_NEAR(texture.sample({10.5, 20.0}, {1.0, 0.0}, {0.0, 1.0}), 0.0, 1e-3);
}

TEST(Texture, DefaultPhotographsLoadFromOpencvDoc) {
  const std::filesystem::path dir = kazeslam::test::opencv_samples_dir();
  const cv::Mat graf = kazeslam::test::load_grey(dir / "graf1.png");
  KAZESLAM_SKIP_IF_MISSING(graf, dir / "graf1.png");
  EXPECT_GE(default_texture_files(dir).size(), 5u);
  const std::vector<Texture> textures = load_textures({});
  ASSERT_EQ(textures.size(), default_texture_files(dir).size());
  EXPECT_EQ(textures.front().width(), graf.cols);
  EXPECT_EQ(textures.front().height(), graf.rows);
}

TEST(Texture, MissingTextureDirectoryIsNamed) {
  try {
    load_textures("/nonexistent/textures");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/textures"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kazeslam::render
