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
  const auto input = fuzz::write_scratch_file("sensor.yaml", {reinterpret_cast<const char*>(data), size});
  fuzz::expect_result_or_clear_error(
      [&] { return io::read_euroc_camera(input); },
      [&](const io::Calibration& calibration) { fuzz::check_calibration(calibration, input.string()); },
      input.filename().string());
  return 0;
}
