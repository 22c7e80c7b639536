// A grey texture with its mip-map pyramid, tiled over a surface by mirrored repetition (so that tile
// borders add no artificial edges or corners for a feature detector to find). Texels are stored as 8-bit
// grey, the precision of the photographs.
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace kazeslam::render {

class Texture {
 public:
  // `image`: 8-bit grey or BGR (converted to grey), or 32-bit float grey in grey levels 0..255 (rounded).
  // Throws std::invalid_argument for an empty image or another type.
  explicit Texture(const cv::Mat& image);

  int width() const { return levels_.front().period_x / 2; }
  int height() const { return levels_.front().period_y / 2; }
  int level_count() const { return static_cast<int>(levels_.size()); }

  // The texture filtered over a pixel's footprint. `uv`: texture coordinates in texels of the full-resolution
  // image (texel (i, j) covers [i, i+1) x [j, j+1)); `footprint_x`, `footprint_y`: how uv changes from one
  // pixel to the next in x and y. Trilinear mip-mapping, with up to kMaxAnisotropy taps along the long
  // axis of the footprint so that surfaces seen at grazing angles keep their detail across the short axis.
  float sample(const Eigen::Vector2d& uv, const Eigen::Vector2d& footprint_x, const Eigen::Vector2d& footprint_y) const;

  static constexpr int kMaxAnisotropy = 4;

 private:
  // One mirrored period (the image and its mirror images, 2 width x 2 height at level 0) repeats; the
  // texels hold the period plus a copy of its first column and row, so a bilinear tap never wraps inside.
  struct Level {
    cv::Mat1b texels;
    int period_x = 0;
    int period_y = 0;
    double inverse_period_x = 1.0;
    double inverse_period_y = 1.0;
    double scale_x = 1.0;  // level texels per full-resolution texel
    double scale_y = 1.0;
  };

  float bilinear(const Level& level, double u, double v) const;
  float trilinear(const Eigen::Vector2d& uv, double level_of_detail) const;

  std::vector<Level> levels_;
};

// The photographs the default scene is papered with: a fixed list of the larger textured images of
// OpenCV's sample data (opencv-doc), those of them present in `samples_dir`. Empty when none are.
std::vector<std::filesystem::path> default_texture_files(const std::filesystem::path& samples_dir);

// Loads textures: every .png/.jpg/.jpeg/.bmp/.tif/.tiff file of `dir` in name order, or, when `dir` is empty,
// default_texture_files() of the opencv-doc directory this library was built with. Throws
// std::runtime_error naming the directory when it does not exist or yields no image, or naming a file that
// cannot be decoded.
std::vector<Texture> load_textures(const std::filesystem::path& dir);

}  // namespace kazeslam::render
