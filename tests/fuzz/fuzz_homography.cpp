// Fuzz target: Oxford homography files (eval::read_homography, nine numbers, image 1 -> image n), which
// the repeatability protocol reads beside each image pair. What reads is a finite matrix that
// eval::repeatability accepts as non-singular.
#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

#include "fuzz/fuzz_support.hpp"
#include "kazeslam/eval/repeatability.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  fuzz::read_as_file("H1to2p", data, size, eval::read_homography,
                     [](const cv::Matx33d& homography, const std::filesystem::path&) {
                       if (!cv::checkRange(homography)) fuzz::fail("read a homography that is not finite");
                       cv::Vec3d singular_values;
                       cv::SVD::compute(homography, singular_values, cv::SVD::NO_UV);
                       if (!(singular_values[2] > 0.0)) fuzz::fail("read a singular homography");
                     });
  return 0;
}
