// Fuzz target: EuRoC's ground-truth CSV (io::read_euroc_ground_truth: integer nanosecond stamps, position,
// quaternion w first, velocities and biases after). What reads has finite, strictly increasing stamps,
// finite positions and unit quaternions.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/reader_checks.hpp"
#include "kazeslam/io/euroc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  fuzz::read_as_file("data.csv", data, size, io::read_euroc_ground_truth,
                     [](const eval::Trajectory& trajectory, const std::filesystem::path& path) {
                       fuzz::check_trajectory(trajectory, path.string());
                     });
  return 0;
}
