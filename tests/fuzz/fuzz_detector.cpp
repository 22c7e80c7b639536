// Fuzz target: the AKAZE detector on small images of any size, depth and content, with any options. The
// input's first bytes pick the image's size and type and the options, the rest fills the pixels. Options
// out of range, and float pixels that are not finite or not in [0, 1], must be refused with
// std::invalid_argument saying so. Everything else detects: on the cpu backend the same keypoints bit for
// bit with one thread and with two (results never depend on the thread count), and on the cpu and
// reference backends each keypoint inside the image, with finite values and a response of at least the
// threshold.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include <opencv2/core.hpp>

#include "fuzz/fuzz_support.hpp"
#include "kazeslam/scalespace/detector.hpp"

namespace kazeslam::fuzz {
namespace {

using scalespace::DetectorOptions;
using scalespace::Keypoints;

DetectorOptions options_from(InputBytes& input) {
  DetectorOptions options;
  options.octaves = input.in_range(0, 6);  // 0 is out of range
  options.sublevels = input.in_range(1, 5);
  options.diffusivity = static_cast<scalespace::Diffusivity>(input.in_range(0, 3));
  options.threshold = std::pow(10.0f, -static_cast<float>(input.in_range(0, 7)));
  options.contrast_percentile = static_cast<float>(input.in_range(0, 10)) / 10.0f;  // 0 and 1 are out of range
  options.contrast_bins = input.in_range(2, 257);                                     // 2 is out of range
  options.border_margin = static_cast<float>(input.in_range(0, 20));
  options.subpixel = input.byte() % 2 == 0;
  options.max_keypoints = input.in_range(0, 5);
  return options;
}

// The pixels as 8- or 16-bit grey, BGR, or floats: in [0, 1] from the bytes, or the bytes' own float bits
// (NaN, infinities, huge and negative values among them).
cv::Mat image_from(InputBytes& input) {
  const int width = input.in_range(1, 48);
  const int height = input.in_range(1, 48);
  const int kind = input.in_range(0, 4);
  const int types[] = {CV_8UC1, CV_16UC1, CV_8UC3, CV_32FC1, CV_32FC1};
  cv::Mat image(height, width, types[kind]);
  const std::string_view bytes = input.rest();
  const std::size_t total = image.total() * image.elemSize();
  auto* pixels = image.ptr<std::uint8_t>();
  for (std::size_t i = 0; i < total; ++i) {
    pixels[i] = bytes.empty() ? 0 : static_cast<std::uint8_t>(bytes[i % bytes.size()]);
  }
  if (kind == 3) {
    for (auto& value : cv::Mat_<float>(image)) {
      std::uint32_t bits;
      std::memcpy(&bits, &value, sizeof bits);
      value = static_cast<float>(bits & 0xff) / 255.0f;
    }
  }
  return image;
}

// The detector's contract for float pixels: finite and in [0, 1].
bool in_unit_range(const cv::Mat& image) {
  if (image.depth() != CV_32F) return true;
  if (!cv::checkRange(image)) return false;
  double low = 0.0, high = 0.0;
  cv::minMaxLoc(image.reshape(1), &low, &high);
  return low >= 0.0 && high <= 1.0;
}

void check_keypoints(const Keypoints& keypoints, const DetectorOptions& options, const cv::Mat& image) {
  const int levels = options.octaves * options.sublevels;
  for (const scalespace::Keypoint& k : keypoints) {
    const bool finite = std::isfinite(k.x) && std::isfinite(k.y) && std::isfinite(k.size) && std::isfinite(k.response);
    if (!finite || k.x < 0.0f || k.y < 0.0f || k.x > static_cast<float>(image.cols) ||
        k.y > static_cast<float>(image.rows) || k.response < options.threshold || k.level < 0 || k.level >= levels) {
      fail("keypoint (" + std::to_string(k.x) + ", " + std::to_string(k.y) + ") size " + std::to_string(k.size) +
           " response " + std::to_string(k.response) + " level " + std::to_string(k.level) + " in a " +
           std::to_string(image.cols) + "x" + std::to_string(image.rows) + " image");
    }
  }
  if (options.max_keypoints > 0 && keypoints.size() > static_cast<std::size_t>(options.max_keypoints)) {
    fail("more keypoints than max_keypoints");
  }
}

bool same_bits(const Keypoints& a, const Keypoints& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0);
}

}  // namespace
}  // namespace kazeslam::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  fuzz::InputBytes input(data, size);
  const scalespace::DetectorOptions options = fuzz::options_from(input);
  const cv::Mat image = fuzz::image_from(input);
  try {
    options.validate();
  } catch (const std::invalid_argument&) {
    try {
      scalespace::Detector detector(options, scalespace::BackendKind::Cpu, 1);
      fuzz::fail("a detector accepted options that validate() refuses");
    } catch (const std::invalid_argument&) {
    }
    return 0;
  }
  const bool unit_pixels = fuzz::in_unit_range(image);
  scalespace::Detector one_thread(options, scalespace::BackendKind::Cpu, 1);
  scalespace::Detector two_threads(options, scalespace::BackendKind::Cpu, 2);
  scalespace::Keypoints keypoints;
  try {
    keypoints = one_thread.detect(image);
  } catch (const std::invalid_argument& error) {
    const std::string_view message = error.what();
    if (unit_pixels) fuzz::fail(std::string("refused an image of finite pixels in [0, 1]: ") + error.what());
    const bool says_why = message.find("NaN or infinite") != std::string_view::npos ||
                          message.find("outside [0, 1]") != std::string_view::npos;
    if (!says_why) {
      fuzz::fail(std::string("refused a float image without saying what is wrong with its values: ") + error.what());
    }
    return 0;
  }
  if (!unit_pixels) fuzz::fail("detected on a float image with values that are not finite or not in [0, 1]");
  fuzz::check_keypoints(keypoints, options, image);
  if (!fuzz::same_bits(keypoints, two_threads.detect(image))) fuzz::fail("two threads found other keypoints than one");
  fuzz::check_keypoints(scalespace::Detector(options, scalespace::BackendKind::Reference, 1).detect(image), options,
                        image);
  return 0;
}
