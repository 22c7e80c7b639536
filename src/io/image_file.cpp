#include "kazeslam/io/image_file.hpp"

#include <stdexcept>
#include <string>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

namespace kazeslam::io {

cv::Mat read_image(const std::filesystem::path& path, int flags) {
  std::error_code unreadable;
  if (!std::filesystem::is_regular_file(path, unreadable)) {
    throw std::runtime_error("image file not found: " + path.string() +
                             (unreadable ? " (" + unreadable.message() + ")" : std::string()));
  }
  cv::Mat image;
  try {
    image = cv::imread(path.string(), flags);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot decode image " + path.string() + ": " + e.what());
  }
  if (image.empty()) throw std::runtime_error("cannot decode image " + path.string());
  return image;
}

void write_image(const std::filesystem::path& path, const cv::Mat& image) {
  // OpenCV's own message for this names neither the file nor the extension.
  if (!cv::haveImageWriter(path.string())) {
    throw std::runtime_error("cannot write image " + path.string() + ": no image format for the extension '" +
                             path.extension().string() + "' (.png, .jpg, .pgm, .ppm, .bmp, .tiff ...)");
  }
  bool written = false;
  try {
    written = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write image " + path.string() + ": " + e.what());
  }
  if (!written) throw std::runtime_error("cannot write image " + path.string());
}

void create_directories(const std::filesystem::path& directory, std::string_view what) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    throw std::runtime_error("cannot create " + std::string(what) + " " + directory.string() + ": " + error.message());
  }
}

}  // namespace kazeslam::io
