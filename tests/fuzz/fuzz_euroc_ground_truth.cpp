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
  const auto input = fuzz::write_scratch_file("data.csv", {reinterpret_cast<const char*>(data), size});
  fuzz::expect_result_or_clear_error(
      [&] { return io::read_euroc_ground_truth(input); },
      [&](const eval::Trajectory& trajectory) { fuzz::check_trajectory(trajectory, input.string()); },
      input.filename().string());
  return 0;
}
