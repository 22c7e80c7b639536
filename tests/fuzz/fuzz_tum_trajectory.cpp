// Fuzz target: TUM trajectory files (eval::read_tum_trajectory), the format of ground truth and of every
// trajectory kazeslam writes. What reads is what the header promises, a trajectory with finite, strictly
// increasing stamps, finite positions and unit quaternions, and it writes and reads back as the same poses
// to the writer's precision (or the writer refuses it, naming the stamps, when two are under a
// microsecond apart).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/reader_checks.hpp"
#include "kazeslam/eval/trajectory.hpp"

namespace kazeslam::fuzz {
namespace {

// Written with microsecond stamps and 9 significant digits: poses read back within those.
void check_written_copy(const eval::Trajectory& original, const eval::Trajectory& copy) {
  if (copy.size() != original.size()) fail("the written copy has another pose count");
  for (std::size_t i = 0; i < copy.size(); ++i) {
    const auto close = [](double a, double b, double tolerance) {
      return std::abs(a - b) <= tolerance * std::max(1.0, std::abs(b));
    };
    bool same = close(copy[i].stamp, original[i].stamp, 1e-6);
    for (int k = 0; k < 3; ++k) same = same && close(copy[i].position[k], original[i].position[k], 1e-8);
    // q and -q are one rotation.
    const double dot = std::abs(copy[i].orientation.dot(original[i].orientation));
    same = same && dot > 1.0 - 1e-12;
    if (!same) fail("pose " + std::to_string(i) + " of the written copy differs from the original");
  }
}

}  // namespace
}  // namespace kazeslam::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  const auto input = fuzz::write_scratch_file("groundtruth.txt", {reinterpret_cast<const char*>(data), size});
  fuzz::expect_result_or_clear_error(
      [&] { return eval::read_tum_trajectory(input); },
      [&](const eval::Trajectory& trajectory) {
        fuzz::check_trajectory(trajectory, input.string());
        const auto copy = fuzz::scratch_directory() / "written.txt";
        try {
          eval::write_tum_trajectory(copy, trajectory);
        } catch (const std::invalid_argument& error) {
          // The one trajectory the reader accepts and the format cannot hold: stamps under 1 us apart.
          if (std::string_view(error.what()).find("not a microsecond apart") == std::string_view::npos) {
            fuzz::fail(std::string("the writer refused a trajectory the reader accepted: ") + error.what());
          }
          return;
        }
        const eval::Trajectory read_back = eval::read_tum_trajectory(copy);
        fuzz::check_trajectory(read_back, copy.string());
        fuzz::check_written_copy(trajectory, read_back);
      },
      input.filename().string());
  return 0;
}
