// Where the tests find their data, and the skip message when it is absent.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#ifndef KAZESLAM_TESTS_WITHOUT_IMAGE_FILES
#include <opencv2/imgcodecs.hpp>
#endif
#include <opencv2/imgproc.hpp>

namespace kazeslam::test {

inline std::filesystem::path shared_dir() { return KAZESLAM_SHARED_DIR; }
inline std::filesystem::path opencv_samples_dir() { return KAZESLAM_OPENCV_SAMPLES_DIR; }

// Loads a grey image, or returns an empty Mat when the file does not exist (the caller skips). A test
// binary built with KAZESLAM_TESTS_WITHOUT_IMAGE_FILES (the GPU kit's, tools/device/, which cannot carry
// opencv_imgcodecs' libraries) reads no image files: its tests on files skip.
#ifdef KAZESLAM_TESTS_WITHOUT_IMAGE_FILES
constexpr const char* kWhyNoTestImage = "this test binary reads no image files, such as the one";
inline cv::Mat load_grey(const std::filesystem::path&) { return {}; }
#else
constexpr const char* kWhyNoTestImage = "test data not found";
inline cv::Mat load_grey(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return {};
  return cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
}
#endif

inline std::filesystem::path graf1_path() { return opencv_samples_dir() / "graf1.png"; }

// graf1.png of opencv-doc resized (area) to 640x480, or an empty image when it is absent.
inline cv::Mat graf_640x480() {
  const cv::Mat grey = load_grey(graf1_path());
  if (grey.empty()) return grey;
  cv::Mat resized;
  cv::resize(grey, resized, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
  return resized;
}

}  // namespace kazeslam::test

// Skips the current test with a message naming the missing file.
#define KAZESLAM_SKIP_IF_MISSING(mat, path)                                                        \
  if ((mat).empty()) GTEST_SKIP() << "skipped: " << kazeslam::test::kWhyNoTestImage << " at "   \
                                  << (path).string() << " (set -DKAZESLAM_SHARED_DIR or install opencv-doc)"
