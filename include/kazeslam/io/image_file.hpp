// Writing an image file with an error that names it, for the modules that write frames (render, viz).
#pragma once

#include <filesystem>

#include <opencv2/core/mat.hpp>

namespace kazeslam::io {

// Writes `image` in the format of the path's extension; throws std::runtime_error "cannot write image PATH"
// (with OpenCV's reason when it gives one) when the file cannot be written.
void write_image(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace kazeslam::io
