#include <stdexcept>
#include <system_error>
#include <utility>

#include <opencv2/imgcodecs.hpp>

#include "io/sequence_readers.hpp"
#include "kazeslam/io/image_file.hpp"

namespace kazeslam::io::detail {

namespace fs = std::filesystem;

namespace {

class ImageListSequence final : public Sequence {
 public:
  ImageListSequence(SequenceInfo info, std::vector<fs::path> images)
      : Sequence(std::move(info)), images_(std::move(images)) {}

  std::string frame_description(std::size_t index) const override {
    check_index(index);
    return images_[index].string();
  }

 private:
  cv::Mat read_image(std::size_t index, ImageMode mode) override {
    try {
      return io::read_image(images_[index], mode == ImageMode::Grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(e.what()) + " (frame " + std::to_string(index) + " of " + name() + ")");
    }
  }

  std::vector<fs::path> images_;
};

}  // namespace

std::unique_ptr<Sequence> make_image_list_sequence(SequenceInfo info, std::vector<fs::path> images) {
  if (images.size() != info.stamps.size()) throw std::logic_error("one image per stamp expected");
  info.missing.clear();
  for (std::size_t i = 0; i < images.size(); ++i) {
    // A path the system cannot even look up (a name beyond its length limit) is as missing as an absent
    // file; the throwing overload would report it without the sequence (found by the TUM list fuzz target).
    std::error_code unreadable;
    if (!fs::is_regular_file(images[i], unreadable)) info.missing.push_back({i, images[i]});
  }
  return std::make_unique<ImageListSequence>(std::move(info), std::move(images));
}

}  // namespace kazeslam::io::detail
