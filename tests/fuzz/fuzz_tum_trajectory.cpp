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

// What a read trajectory must be, and that it writes and reads back as itself.
void check_read_trajectory(const eval::Trajectory& trajectory, const std::filesystem::path& path) {
  check_trajectory(trajectory, path.string());
  const auto copy = scratch_directory() / "written.txt";
  try {
    eval::write_tum_trajectory(copy, trajectory);
  } catch (const std::invalid_argument& error) {
    // The one trajectory the reader accepts and the format cannot hold: stamps under 1 us apart.
    if (std::string_view(error.what()).find("not a microsecond apart") == std::string_view::npos) {
      fail(std::string("the writer refused a trajectory the reader accepted: ") + error.what());
    }
    return;
  }
  const eval::Trajectory read_back = eval::read_tum_trajectory(copy);
  check_trajectory(read_back, copy.string());
  check_written_copy(trajectory, read_back);
}

}  // namespace
}  // namespace kazeslam::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  fuzz::read_as_file("groundtruth.txt", data, size, eval::read_tum_trajectory, fuzz::check_read_trajectory);
  return 0;
}
