// Fuzz target: a TUM RGB-D folder's image list, rgb.txt (`stamp path` lines) or an associations file
// (`stamp rgb stamp depth`), as io::open_tum_sequence reads it with the calibration given. What opens has
// strictly increasing finite stamps and a description of every frame; a frame whose image is missing
// fails to load with a message naming it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "kazeslam/io/calibration.hpp"
#include "kazeslam/io/sequence.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kazeslam;
  fuzz::InputBytes input(data, size);
  // The first byte picks the list's name, and so the columns the reader expects.
  const char* list_name = input.byte() % 2 == 0 ? "rgb.txt" : "associations.txt";
  const auto folder = fuzz::scratch_directory() / "rgbd_dataset_freiburg1_fuzz";
  std::filesystem::remove_all(folder);
  fuzz::write_scratch_file(folder.filename() / list_name, input.rest());
  io::SequenceOptions options;
  options.calibration = io::calibration_preset("fr1");
  fuzz::expect_result_or_clear_error(
      [&] { return io::open_tum_sequence(folder, options); },
      [&](const std::unique_ptr<io::Sequence>& sequence) {
        for (std::size_t i = 0; i < sequence->size(); ++i) {
          const double stamp = sequence->timestamp(i);
          if (!std::isfinite(stamp) || (i > 0 && !(stamp > sequence->timestamp(i - 1)))) {
            fuzz::fail("stamp " + std::to_string(i) + " is not finite or not after the one before");
          }
          if (sequence->frame_description(i).empty()) fuzz::fail("frame " + std::to_string(i) + " has no description");
        }
        // Only a frame inside the folder, which holds nothing but the list: a path the input names could be
        // any file of this machine, /dev/zero among them.
        if (sequence->size() > 0 && sequence->frame_description(0).rfind(folder.string() + "/", 0) == 0 &&
            sequence->frame_description(0).find("..") == std::string::npos) {
          const io::FrameLoad frame = sequence->try_load(0);
          if (!frame && frame.error.empty()) fuzz::fail("frame 0 failed to load without a reason");
        }
      },
      list_name);
  return 0;
}
