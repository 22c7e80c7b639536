#include "kazeslam/io/image_file.hpp"

#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

namespace kazeslam::io {

void write_image(const std::filesystem::path& path, const cv::Mat& image) {
  bool written = false;
  try {
    written = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write image " + path.string() + ": " + e.what());
  }
  if (!written) throw std::runtime_error("cannot write image " + path.string());
}

}  // namespace kazeslam::io
