// TUM RGB-D folders: rgb.txt or the associations file of associate.py, groundtruth.txt, and the camera from
// a YAML file or the folder's name.
#include <array>
#include <optional>
#include <stdexcept>
#include <string>

#include "io/sequence_readers.hpp"
#include "io/text_lines.hpp"

namespace kazeslam::io {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::string_view, 3> kAssociationFileNames = {"associations.txt", "associate.txt",
                                                                   "association.txt"};
constexpr std::array<std::string_view, 2> kCalibrationFileNames = {"calibration.yaml", "camera.yaml"};
constexpr std::array<std::string_view, 3> kCameraNames = {"freiburg1", "freiburg2", "freiburg3"};
constexpr std::array<std::string_view, 3> kCameraPresets = {"fr1", "fr2", "fr3"};

constexpr std::size_t kRgbListFields = 2;      // timestamp filename
constexpr std::size_t kAssociationFields = 4;  // t_rgb rgb t_depth depth

struct TumList {
  SequenceLayout layout = SequenceLayout::TumRgbList;
  std::vector<double> stamps;
  std::vector<fs::path> images;
};

// The first data line decides between the two variants; every later line must have as many fields.
TumList read_tum_list(const fs::path& list) {
  TumList result;
  std::size_t field_count = 0;
  std::size_t first_line = 0;
  detail::StampOrder order;
  detail::for_each_data_line(list, [&](std::string_view line, std::size_t line_number) {
    const std::vector<std::string_view> fields = detail::split_words(line);
    if (field_count == 0) {
      if (fields.size() != kRgbListFields && fields.size() != kAssociationFields) {
        throw detail::LineError("expected `timestamp filename` (rgb.txt) or `t_rgb rgb t_depth depth` "
                                "(associations), found " + std::to_string(fields.size()) + " fields");
      }
      field_count = fields.size();
      first_line = line_number;
    } else if (fields.size() != field_count) {
      throw detail::LineError("expected " + std::to_string(field_count) + " fields as on line " +
                              std::to_string(first_line) + ", found " + std::to_string(fields.size()));
    }
    const double stamp = detail::parse_number(fields[0], "timestamp");
    if (field_count == kAssociationFields) detail::parse_number(fields[2], "depth timestamp");
    order.check(stamp, line_number);
    result.stamps.push_back(stamp);
    result.images.push_back(list.parent_path() / fields[1]);
  });
  if (result.stamps.empty()) throw std::runtime_error("no frames listed in " + list.string());
  result.layout = field_count == kAssociationFields ? SequenceLayout::TumAssociations : SequenceLayout::TumRgbList;
  return result;
}

std::optional<detail::SourcedCalibration> dataset_calibration(const fs::path& directory) {
  for (std::string_view name : kCalibrationFileNames) {
    const fs::path file = directory / name;
    if (fs::is_regular_file(file)) return detail::SourcedCalibration{read_calibration_yaml(file), file.string()};
  }
  const std::string folder = detail::sequence_name(directory);
  for (std::size_t i = 0; i < kCameraNames.size(); ++i) {
    if (folder.find(kCameraNames[i]) != std::string::npos) {
      return detail::SourcedCalibration{calibration_preset(kCameraPresets[i]),
                                        "preset " + std::string(kCameraPresets[i]) + " (from the folder name)"};
    }
  }
  return std::nullopt;
}

}  // namespace

namespace detail {

std::optional<fs::path> find_tum_list(const fs::path& directory) {
  if (fs::is_regular_file(directory / "rgb.txt")) return directory / "rgb.txt";
  for (std::string_view name : kAssociationFileNames) {
    if (fs::is_regular_file(directory / name)) return directory / name;
  }
  return std::nullopt;
}

}  // namespace detail

std::unique_ptr<Sequence> open_tum_sequence(const fs::path& directory_or_list, const SequenceOptions& options) {
  const bool is_list = fs::is_regular_file(directory_or_list);
  const fs::path directory =
      !is_list ? directory_or_list : directory_or_list.has_parent_path() ? directory_or_list.parent_path() : ".";
  const std::optional<fs::path> list = is_list ? directory_or_list : detail::find_tum_list(directory);
  if (!list) {
    throw std::runtime_error("not a TUM RGB-D folder: " + directory.string() +
                             " (no rgb.txt, associations.txt, associate.txt or association.txt)");
  }
  TumList frames = read_tum_list(*list);

  SequenceInfo info;
  info.layout = frames.layout;
  info.path = directory_or_list;
  info.name = detail::sequence_name(directory);
  info.stamps = std::move(frames.stamps);
  if (const fs::path ground_truth = directory / "groundtruth.txt"; fs::is_regular_file(ground_truth)) {
    info.ground_truth = eval::read_tum_trajectory(ground_truth);
  }
  detail::settle_calibration(
      info, options, [&] { return dataset_calibration(directory); },
      "no calibration.yaml or camera.yaml, and the folder name names no freiburg1/2/3 camera");
  return detail::make_image_list_sequence(std::move(info), std::move(frames.images));
}

}  // namespace kazeslam::io
