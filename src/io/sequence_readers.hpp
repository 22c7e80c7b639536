// What the readers of the different layouts share: the calibration rule, naming, file kinds, and the
// sequence of listed image files that TUM, EuRoC and image folders all are.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kazeslam/io/sequence.hpp"

namespace kazeslam::io::detail {

struct SourcedCalibration {
  Calibration calibration;
  std::string source;
};

// Sets info.calibration and its source: the caller's calibration, else `from_dataset()` (called only then),
// else nothing when the options allow it. Throws std::runtime_error naming the sequence and `looked_for`
// (where the dataset's calibration would have been) otherwise.
void settle_calibration(SequenceInfo& info, const SequenceOptions& options,
                        const std::function<std::optional<SourcedCalibration>()>& from_dataset,
                        std::string_view looked_for);

// `fps` when it is positive and finite; throws std::invalid_argument naming `sequence` otherwise.
double checked_frame_rate(double fps, const std::filesystem::path& sequence);

// i / fps for i = 0 .. count - 1.
std::vector<double> stamps_at_rate(std::size_t count, double fps);

// The last component of the path, also for "folder/" and ".".
std::string sequence_name(const std::filesystem::path& path);

// The TUM list in `directory`: rgb.txt, else the first of associations.txt, associate.txt, association.txt.
std::optional<std::filesystem::path> find_tum_list(const std::filesystem::path& directory);

bool has_image_extension(const std::filesystem::path& path);
bool has_video_extension(const std::filesystem::path& path);

// A sequence of image files, one per stamp of `info` (info.missing is filled here, by checking the disk).
std::unique_ptr<Sequence> make_image_list_sequence(SequenceInfo info, std::vector<std::filesystem::path> images);

}  // namespace kazeslam::io::detail
