// Fuzz target: EuRoC's cam0/sensor.yaml (io::read_euroc_camera), read by kazeslam's own reader of its
// top-level entries, since cv::FileStorage trips over its matrices and tags. What reads is a valid
// calibration (io::validate).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/reader_checks.hpp"
#include "kazeslam/io/euroc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  fuzz::read_as_file("sensor.yaml", data, size, io::read_euroc_camera,
                     [](const io::Calibration& calibration, const std::filesystem::path& path) {
                       fuzz::check_calibration(calibration, path.string());
                     });
  return 0;
}
