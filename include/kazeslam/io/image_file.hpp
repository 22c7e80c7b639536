// Writing image files and their folders with errors that name them, for the modules that write frames
// (render, viz).
#pragma once

#include <filesystem>
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace kazeslam::io {

// Writes `image` in the format of the path's extension; throws std::runtime_error "cannot write image PATH"
// (with OpenCV's reason when it gives one) when the file cannot be written.
void write_image(const std::filesystem::path& path, const cv::Mat& image);

// Creates `directory` and its parents when missing; throws std::runtime_error "cannot create WHAT PATH:
// REASON" when it cannot.
void create_directories(const std::filesystem::path& directory, std::string_view what);

}  // namespace kazeslam::io
