#include "kazeslam/render/texture.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "kazeslam/io/image_file.hpp"

namespace kazeslam::render {

namespace fs = std::filesystem;

namespace {

// floor() without a library call: the baseline x86-64 target has no rounding instruction.
int floor_to_int(double x) {
  const int truncated = static_cast<int>(x);
  return truncated > x ? truncated - 1 : truncated;
}

// i modulo a positive period for either sign of i, by a multiplication with the period's inverse rather
// than an integer division; the rounded quotient can put the result one period off, taken back here.
int wrap(int i, int period, double inverse_period) {
  int m = i - period * floor_to_int(i * inverse_period);
  if (m >= period) m -= period;
  if (m < 0) m += period;
  return m;
}

cv::Mat1b to_grey_bytes(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("texture image is empty");
  cv::Mat1b grey;
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.type() == CV_8UC1 || image.type() == CV_32FC1) {
    image.convertTo(grey, CV_8U);
  } else {
    throw std::invalid_argument("texture image must be 8-bit grey or BGR, or float grey; got OpenCV type " +
                                std::to_string(image.type()));
  }
  return grey;
}

// The image beside its left-right mirror image, above their up-down mirror images.
cv::Mat1b mirrored_period(const cv::Mat1b& image) {
  cv::Mat1b flipped_x;
  cv::Mat1b top;
  cv::Mat1b bottom;
  cv::Mat1b period;
  cv::flip(image, flipped_x, 1);
  cv::hconcat(image, flipped_x, top);
  cv::flip(top, bottom, 0);
  cv::vconcat(top, bottom, period);
  return period;
}

bool is_image_file(const fs::path& path) {
  static const std::array<std::string, 6> kExtensions = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"};
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(kExtensions.begin(), kExtensions.end(), extension) != kExtensions.end();
}

}  // namespace

Texture::Texture(const cv::Mat& image) {
  cv::Mat1b period = mirrored_period(to_grey_bytes(image));
  const int full_period_x = period.cols;
  const int full_period_y = period.rows;
  // Each level halves the previous one by area averaging, down to a single texel.
  while (true) {
    Level level;
    level.period_x = period.cols;
    level.period_y = period.rows;
    level.inverse_period_x = 1.0 / period.cols;
    level.inverse_period_y = 1.0 / period.rows;
    level.scale_x = static_cast<double>(period.cols) / full_period_x;
    level.scale_y = static_cast<double>(period.rows) / full_period_y;
    cv::copyMakeBorder(period, level.texels, 0, 1, 0, 1, cv::BORDER_WRAP);
    levels_.push_back(std::move(level));
    if (period.cols == 1 && period.rows == 1) break;
    cv::Mat1b next;
    cv::resize(period, next, cv::Size((period.cols + 1) / 2, (period.rows + 1) / 2), 0, 0, cv::INTER_AREA);
    period = next;
  }
}

float Texture::bilinear(const Level& level, double u, double v) const {
  // Texel centres lie at half-integer coordinates.
  const double x = u * level.scale_x - 0.5;
  const double y = v * level.scale_y - 0.5;
  const int x_floor = floor_to_int(x);
  const int y_floor = floor_to_int(y);
  const auto wx = static_cast<float>(x - x_floor);
  const auto wy = static_cast<float>(y - y_floor);
  const int x0 = wrap(x_floor, level.period_x, level.inverse_period_x);
  const int y0 = wrap(y_floor, level.period_y, level.inverse_period_y);
  const std::uint8_t* row0 = level.texels[y0];
  const std::uint8_t* row1 = level.texels[y0 + 1];
  const float top = row0[x0] + wx * static_cast<float>(row0[x0 + 1] - row0[x0]);
  const float bottom = row1[x0] + wx * static_cast<float>(row1[x0 + 1] - row1[x0]);
  return top + wy * (bottom - top);
}

float Texture::trilinear(const Eigen::Vector2d& uv, double level_of_detail) const {
  const double lod = std::clamp(level_of_detail, 0.0, static_cast<double>(levels_.size() - 1));
  const auto fine = static_cast<std::size_t>(lod);
  const auto blend = static_cast<float>(lod - static_cast<double>(fine));
  const float fine_value = bilinear(levels_[fine], uv.x(), uv.y());
  if (blend == 0.0f) return fine_value;
  return fine_value + blend * (bilinear(levels_[fine + 1], uv.x(), uv.y()) - fine_value);
}

float Texture::sample(const Eigen::Vector2d& uv, const Eigen::Vector2d& footprint_x,
                      const Eigen::Vector2d& footprint_y) const {
  const double length_x = footprint_x.norm();
  const double length_y = footprint_y.norm();
  const Eigen::Vector2d& major = length_x >= length_y ? footprint_x : footprint_y;
  const double major_length = std::max(length_x, length_y);
  const double minor_length = std::min(length_x, length_y);
  // Rounded rather than rounded up: a footprint 1.3 times longer than wide is filtered a little wider
  // across rather than at twice the cost.
  int taps = kMaxAnisotropy;
  if (minor_length * kMaxAnisotropy > major_length) {
    taps = std::max(1, static_cast<int>(major_length / minor_length + 0.5));
  }
  // The level of detail only blends two levels, so single precision is plenty (and faster).
  const auto filter_width = static_cast<float>(std::max(minor_length, major_length / taps));
  const double lod = filter_width > 1.0f ? std::log2(filter_width) : 0.0;
  if (taps == 1) return trilinear(uv, lod);
  float sum = 0.0f;
  for (int tap = 0; tap < taps; ++tap) {
    sum += trilinear(uv + major * ((tap + 0.5) / taps - 0.5), lod);
  }
  return sum / static_cast<float>(taps);
}

std::vector<fs::path> default_texture_files(const fs::path& samples_dir) {
  // Larger photographs with detail at many scales; one image of each of OpenCV's stereo/affine pairs.
  static const std::array<const char*, 12> kNames = {
      "graf1.png", "baboon.jpg",       "fruits.jpg",       "building.jpg",     "board.jpg",      "leuvenA.jpg",
      "aloeL.jpg", "starry_night.jpg", "ela_original.jpg", "rubberwhale1.png", "chicky_512.png", "box_in_scene.png"};
  std::vector<fs::path> files;
  for (const char* name : kNames) {
    if (fs::is_regular_file(samples_dir / name)) files.push_back(samples_dir / name);
  }
  return files;
}

std::vector<Texture> load_textures(const fs::path& dir) {
  std::vector<fs::path> files;
  fs::path source = dir;
  if (dir.empty()) {
    source = KAZESLAM_OPENCV_SAMPLES_DIR;
    files = default_texture_files(source);
  } else {
    if (!fs::is_directory(dir)) throw std::runtime_error("texture directory not found: " + dir.string());
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file() && is_image_file(entry.path())) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) {
    throw std::runtime_error("no texture images found in " + source.string() +
                             (dir.empty() ? " (install opencv-doc or pass a texture directory)" : ""));
  }
  std::vector<Texture> textures;
  for (const fs::path& file : files) {
    textures.emplace_back(io::read_image(file, cv::IMREAD_GRAYSCALE));
  }
  return textures;
}

}  // namespace kazeslam::render
