// A folder of images in name order, stamped by a frame rate.
#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>

#include "io/sequence_readers.hpp"

namespace kazeslam::io {

namespace fs = std::filesystem;

namespace {

bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

std::size_t end_of_digits(std::string_view text, std::size_t pos) {
  while (pos < text.size() && is_digit(text[pos])) ++pos;
  return pos;
}

// "frame2" before "frame10": runs of digits compare by value (by length once leading zeros are gone, which
// needs no integer type wide enough), everything else character by character. Names equal by that rule
// ("img01", "img1") fall back to plain order so that the order stays strict.
bool natural_less(std::string_view a, std::string_view b) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < a.size() && j < b.size()) {
    if (is_digit(a[i]) && is_digit(b[j])) {
      const std::size_t a_end = end_of_digits(a, i);
      const std::size_t b_end = end_of_digits(b, j);
      std::string_view a_number = a.substr(i, a_end - i);
      std::string_view b_number = b.substr(j, b_end - j);
      a_number.remove_prefix(std::min(a_number.find_first_not_of('0'), a_number.size()));
      b_number.remove_prefix(std::min(b_number.find_first_not_of('0'), b_number.size()));
      if (a_number.size() != b_number.size()) return a_number.size() < b_number.size();
      if (a_number != b_number) return a_number < b_number;
      i = a_end;
      j = b_end;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;
}

double frame_rate(const fs::path& directory, const SequenceOptions& options) {
  std::optional<double> fps = options.fps;
  if (!fps && options.calibration) fps = options.calibration->fps;
  if (!fps) {
    throw std::invalid_argument("image folder " + directory.string() +
                                " needs a frame rate to stamp its frames: give one (fps), or a calibration");
  }
  return detail::checked_frame_rate(*fps, directory);
}

}  // namespace

std::unique_ptr<Sequence> open_image_folder(const fs::path& directory, const SequenceOptions& options) {
  if (!fs::is_directory(directory)) throw std::runtime_error("image folder not found: " + directory.string());
  std::vector<fs::path> images;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory)) {
    if (entry.is_regular_file() && detail::has_image_extension(entry.path())) images.push_back(entry.path());
  }
  if (images.empty()) throw std::runtime_error("no images in " + directory.string());
  std::sort(images.begin(), images.end(), [](const fs::path& a, const fs::path& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });

  const double fps = frame_rate(directory, options);
  SequenceInfo info;
  info.layout = SequenceLayout::ImageFolder;
  info.path = directory;
  info.name = detail::sequence_name(directory);
  info.stamps = detail::stamps_at_rate(images.size(), fps);
  detail::settle_calibration(
      info, options, [] { return std::optional<detail::SourcedCalibration>(); }, "an image folder carries none");
  return detail::make_image_list_sequence(std::move(info), std::move(images));
}

}  // namespace kazeslam::io
