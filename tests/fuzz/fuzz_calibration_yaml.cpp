// Fuzz target: calibration files in ORB-SLAM's YAML layout (io::read_calibration_yaml). What reads is a
// valid calibration (io::validate) and writes and reads back as the same values, bit for bit.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/reader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  const auto input = fuzz::write_scratch_file("camera.yaml", {reinterpret_cast<const char*>(data), size});
  fuzz::expect_result_or_clear_error(
      [&] { return io::read_calibration_yaml(input); },
      [&](const io::Calibration& calibration) {
        fuzz::check_calibration(calibration, input.string());
        const auto copy = fuzz::scratch_directory() / "written.yaml";
        io::write_calibration_yaml(copy, calibration);
        if (!(io::read_calibration_yaml(copy) == calibration)) fuzz::fail("the written copy reads back differently");
      },
      input.filename().string());
  return 0;
}
