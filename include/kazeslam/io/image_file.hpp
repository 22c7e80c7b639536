// Reading and writing image files, and making their folders, with errors that name them.
#pragma once

#include <filesystem>
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace kazeslam::io {

// Reads an image file with cv::imread's `flags` (cv::IMREAD_GRAYSCALE, ...); throws std::runtime_error
// "image file not found: PATH" or "cannot decode image PATH" (with OpenCV's reason when it throws one: a
// header claiming more pixels than it will read, say).
cv::Mat read_image(const std::filesystem::path& path, int flags);

// Writes `image` in the format of the path's extension; throws std::runtime_error "cannot write image PATH"
// (with OpenCV's reason when it gives one) when the file cannot be written.
void write_image(const std::filesystem::path& path, const cv::Mat& image);

// Creates `directory` and its parents when missing; throws std::runtime_error "cannot create WHAT PATH:
// REASON" when it cannot.
void create_directories(const std::filesystem::path& directory, std::string_view what);

}  // namespace kazeslam::io
