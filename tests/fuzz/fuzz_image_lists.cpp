// Fuzz target: the image lists of sequence folders, a TUM RGB-D folder's rgb.txt (`stamp path` lines) or
// associations file (`stamp rgb stamp depth`), through io::open_tum_sequence, and a EuRoC folder's
// mav0/cam0/data.csv (`nanoseconds,filename`), through io::open_euroc_sequence, with the calibration
// given. The input's first byte picks the list (its value modulo 3: 'r' rgb.txt, 'a' associations, 'e'
// EuRoC), the rest is the list. What opens has strictly increasing finite stamps and a description of
// every frame; a frame whose image is missing fails to load with a message naming it.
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
  struct List {
    const char* folder;
    const char* file;  // in the folder
    bool euroc;
  };
  const List lists[] = {{"rgbd_dataset_freiburg1_fuzz", "rgb.txt", false},
                        {"rgbd_dataset_freiburg1_fuzz", "associations.txt", false},
                        {"MH_01_fuzz", "mav0/cam0/data.csv", true}};
  const List& list = lists[input.byte() % 3];
  const auto folder = fuzz::scratch_directory() / list.folder;
  std::filesystem::remove_all(folder);
  fuzz::write_scratch_file(std::filesystem::path(list.folder) / list.file, input.rest());
  io::SequenceOptions options;
  options.calibration = io::calibration_preset("fr1");
  fuzz::expect_result_or_clear_error(
      [&] { return list.euroc ? io::open_euroc_sequence(folder, options) : io::open_tum_sequence(folder, options); },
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
      std::filesystem::path(list.file).filename().string());
  return 0;
}
