#include "kazeslam/io/sequence.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <opencv2/core.hpp>

#include "io/sequence_readers.hpp"

namespace kazeslam::io {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::string_view, 9> kImageExtensions = {".png", ".jpg",  ".jpeg", ".bmp", ".tif",
                                                              ".tiff", ".pgm", ".ppm",  ".webp"};
constexpr std::array<std::string_view, 9> kVideoExtensions = {".avi", ".mp4",  ".mkv",  ".mov", ".m4v",
                                                              ".mpg", ".mpeg", ".webm", ".wmv"};

std::string lowercase_extension(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

template <std::size_t N>
bool extension_in(const fs::path& path, const std::array<std::string_view, N>& extensions) {
  return std::find(extensions.begin(), extensions.end(), lowercase_extension(path)) != extensions.end();
}

bool holds_images(const fs::path& directory) {
  for (const fs::directory_entry& entry : fs::directory_iterator(directory)) {
    if (entry.is_regular_file() && detail::has_image_extension(entry.path())) return true;
  }
  return false;
}

}  // namespace

std::string_view layout_name(SequenceLayout layout) {
  switch (layout) {
    case SequenceLayout::TumRgbList: return "tum-rgb";
    case SequenceLayout::TumAssociations: return "tum-associations";
    case SequenceLayout::Euroc: return "euroc";
    case SequenceLayout::ImageFolder: return "image-folder";
    case SequenceLayout::Video: return "video";
  }
  throw std::invalid_argument("unknown SequenceLayout value");
}

Sequence::Sequence(SequenceInfo info) : info_(std::move(info)) {}

Sequence::~Sequence() = default;

void Sequence::check_index(std::size_t index) const {
  if (index >= size()) {
    throw std::out_of_range("frame " + std::to_string(index) + " of " + info_.name + " does not exist (" +
                            std::to_string(size()) + " frames)");
  }
}

double Sequence::timestamp(std::size_t index) const {
  check_index(index);
  return info_.stamps[index];
}

double Sequence::duration() const { return size() < 2 ? 0.0 : info_.stamps.back() - info_.stamps.front(); }

double Sequence::rate() const { return size() < 2 ? 0.0 : static_cast<double>(size() - 1) / duration(); }

cv::Mat Sequence::load(std::size_t index, ImageMode mode) {
  check_index(index);
  return read_image(index, mode);
}

FrameLoad Sequence::try_load(std::size_t index, ImageMode mode) {
  check_index(index);
  try {
    return {read_image(index, mode), {}};
  } catch (const std::runtime_error& e) {
    return {{}, e.what()};
  } catch (const cv::Exception& e) {
    return {{}, e.what()};
  }
}

namespace detail {

void settle_calibration(SequenceInfo& info, const SequenceOptions& options,
                        const std::function<std::optional<SourcedCalibration>()>& from_dataset,
                        std::string_view looked_for) {
  if (options.calibration) {
    validate(*options.calibration, "calibration given for " + info.path.string());
    info.calibration = options.calibration;
    info.calibration_source = options.calibration_source;
    return;
  }
  if (std::optional<SourcedCalibration> found = from_dataset()) {
    info.calibration = found->calibration;
    info.calibration_source = std::move(found->source);
    return;
  }
  if (options.require_calibration) {
    throw std::runtime_error("no calibration for " + info.path.string() + " (" + std::string(looked_for) +
                             "): give one, a preset (fr1, fr2, fr3) or a YAML file");
  }
  info.calibration_source = "none";
}

double checked_frame_rate(double fps, const fs::path& sequence) {
  if (!(std::isfinite(fps) && fps > 0.0)) {
    throw std::invalid_argument("frame rate for " + sequence.string() + " must be positive and finite");
  }
  return fps;
}

std::vector<double> stamps_at_rate(std::size_t count, double fps) {
  std::vector<double> stamps(count);
  for (std::size_t i = 0; i < count; ++i) stamps[i] = static_cast<double>(i) / fps;
  return stamps;
}

std::string sequence_name(const fs::path& path) {
  fs::path normal = fs::absolute(path).lexically_normal();
  if (!normal.has_filename()) normal = normal.parent_path();  // "folder/" ends in an empty component
  return normal.filename().string();
}

bool has_image_extension(const fs::path& path) { return extension_in(path, kImageExtensions); }

bool has_video_extension(const fs::path& path) { return extension_in(path, kVideoExtensions); }

}  // namespace detail

std::unique_ptr<Sequence> open_sequence(const fs::path& path, const SequenceOptions& options) {
  if (!fs::exists(path)) throw std::runtime_error("sequence not found: " + path.string());
  if (fs::is_directory(path)) {
    if (detail::find_tum_list(path)) return open_tum_sequence(path, options);
    if (fs::is_directory(path / "mav0")) return open_euroc_sequence(path, options);
    if (holds_images(path)) return open_image_folder(path, options);
  } else if (fs::is_regular_file(path)) {
    if (detail::has_video_extension(path)) return open_video(path, options);
    if (path.extension() == ".txt") return open_tum_sequence(path, options);
  }
  throw std::runtime_error("unknown sequence layout: " + path.string() +
                           " (expected a TUM RGB-D folder with rgb.txt or associations.txt, an EuRoC folder "
                           "with mav0/, a folder of images or a video file such as .avi or .mp4)");
}

}  // namespace kazeslam::io
