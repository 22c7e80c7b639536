// Fuzz target: calibration files in ORB-SLAM's YAML layout (io::read_calibration_yaml). What reads is a
// valid calibration (io::validate) and writes and reads back as the same values, bit for bit.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/reader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  fuzz::read_as_file("camera.yaml", data, size, io::read_calibration_yaml,
                     [](const io::Calibration& calibration, const std::filesystem::path& path) {
                       fuzz::check_calibration(calibration, path.string());
                       const auto copy = fuzz::scratch_directory() / "written.yaml";
                       io::write_calibration_yaml(copy, calibration);
                       if (!(io::read_calibration_yaml(copy) == calibration)) {
                         fuzz::fail("the written copy reads back differently");
                       }
                     });
  return 0;
}
