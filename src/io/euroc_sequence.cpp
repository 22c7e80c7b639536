// EuRoC MAV folders (ASL layout): the images of cam0, their sensor.yaml and the ground-truth state.
#include <stdexcept>
#include <string>

#include "io/sequence_readers.hpp"
#include "io/text_lines.hpp"
#include "kazeslam/io/euroc.hpp"

namespace kazeslam::io {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kImageListFields = 2;  // timestamp [ns],filename

}  // namespace

std::unique_ptr<Sequence> open_euroc_sequence(const fs::path& directory, const SequenceOptions& options) {
  const fs::path camera = directory / "mav0" / "cam0";
  const fs::path list = camera / "data.csv";
  if (!fs::is_regular_file(list)) {
    throw std::runtime_error("not a EuRoC folder: " + directory.string() + " (no mav0/cam0/data.csv)");
  }

  SequenceInfo info;
  info.layout = SequenceLayout::Euroc;
  info.path = directory;
  info.name = detail::sequence_name(directory);
  std::vector<fs::path> images;
  detail::StampOrder order;
  detail::for_each_data_line(list, [&](std::string_view line, std::size_t line_number) {
    const std::vector<std::string_view> fields = detail::split_commas(line);
    if (fields.size() != kImageListFields) {
      throw detail::LineError("expected `timestamp [ns],filename`, found " + std::to_string(fields.size()) + " fields");
    }
    const double stamp = detail::seconds_from_nanoseconds(detail::parse_integer(fields[0], "timestamp [ns]"));
    order.check(stamp, line_number);
    info.stamps.push_back(stamp);
    images.push_back(camera / "data" / fields[1]);
  });
  if (info.stamps.empty()) throw std::runtime_error("no frames listed in " + list.string());

  if (const fs::path ground_truth = directory / "mav0" / "state_groundtruth_estimate0" / "data.csv";
      fs::is_regular_file(ground_truth)) {
    info.ground_truth = read_euroc_ground_truth(ground_truth);
  }
  const fs::path sensor = camera / "sensor.yaml";
  detail::settle_calibration(
      info, options,
      [&]() -> std::optional<detail::SourcedCalibration> {
        if (!fs::is_regular_file(sensor)) return std::nullopt;
        return detail::SourcedCalibration{read_euroc_camera(sensor), sensor.string()};
      },
      "no " + sensor.string());
  return detail::make_image_list_sequence(std::move(info), std::move(images));
}

}  // namespace kazeslam::io
