// Small scenes, cameras and folders for the renderer tests: textures whose features sit at known texel
// coordinates, so that their image positions follow from the projection alone.
#pragma once

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "kazeslam/eval/trajectory.hpp"
#include "kazeslam/io/calibration.hpp"
#include "kazeslam/render/scene.hpp"
#include "kazeslam/render/texture.hpp"

namespace kazeslam::render::test {

constexpr std::uint8_t kDark = 30;
constexpr std::uint8_t kBright = 220;

// An undistorted camera; the principal point is off-centre on purpose.
inline io::Calibration pinhole(int width, int height, double focal) {
  io::Calibration c;
  c.fx = focal;
  c.fy = focal * 1.01;
  c.cx = 0.5 * width + 1.3;
  c.cy = 0.5 * height - 0.7;
  c.width = width;
  c.height = height;
  c.fps = 30.0;
  return c;
}

inline Texture constant_texture(std::uint8_t value) { return Texture(cv::Mat1b(1, 1, value)); }

// Dark top-left and bottom-right quadrants: mirrored tiling puts an X-corner at the centre of each copy,
// texel (size/2, size/2) + period * (i, j), and no other corner or edge crossing.
inline Texture quadrant_texture(int size) {
  cv::Mat1b image(size, size, kBright);
  image(cv::Rect(0, 0, size / 2, size / 2)).setTo(kDark);
  image(cv::Rect(size / 2, size / 2, size / 2, size / 2)).setTo(kDark);
  return Texture(image);
}

// Left half dark, right half bright: vertical edges at u = size/2 + size * k, alternating in sign.
inline Texture vertical_edge_texture(int size) {
  cv::Mat1b image(size, size, kBright);
  image.colRange(0, size / 2).setTo(kDark);
  return Texture(image);
}

inline FaceMaterial material(int texture, double texel_size_m, Eigen::Vector2d offset = Eigen::Vector2d::Zero()) {
  FaceMaterial m;
  m.texture = texture;
  m.texel_size_m = texel_size_m;
  m.offset_texels = offset;
  return m;
}

inline TexturedBox uniform_box(const Eigen::AlignedBox3d& bounds, const FaceMaterial& face) {
  TexturedBox box{bounds, {}};
  box.faces.fill(face);
  return box;
}

inline eval::StampedPose pose_at(double stamp, const Eigen::Vector3d& position,
                                 const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity()) {
  eval::StampedPose pose;
  pose.stamp = stamp;
  pose.position = position;
  pose.orientation = orientation.normalized();
  return pose;
}

// Camera orientation from small rotations about its own axes (x right, y down, z forward), in degrees.
inline Eigen::Quaterniond tilted(double about_x_deg, double about_y_deg, double about_z_deg) {
  const double degree = std::numbers::pi / 180.0;
  return Eigen::Quaterniond(Eigen::AngleAxisd(about_y_deg * degree, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(about_x_deg * degree, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(about_z_deg * degree, Eigen::Vector3d::UnitZ()));
}

// A fresh directory under the system's temporary directory per test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("kazeslam_render_") + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Two random-noise photographs, so that sequence tests do not depend on opencv-doc.
  std::filesystem::path make_texture_dir() const {
    const std::filesystem::path textures = dir_ / "textures";
    std::filesystem::create_directories(textures);
    cv::RNG random(7);
    for (int i = 0; i < 2; ++i) {
      cv::Mat1b image(96, 128);
      random.fill(image, cv::RNG::UNIFORM, 0, 256);
      cv::imwrite((textures / ("noise" + std::to_string(i) + ".png")).string(), image);
    }
    return textures;
  }

  std::filesystem::path dir_;
};

}  // namespace kazeslam::render::test
