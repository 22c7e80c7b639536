#include <stdexcept>
#include <utility>

#include <opencv2/imgcodecs.hpp>

#include "io/sequence_readers.hpp"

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
    const fs::path& file = images_[index];
    const std::string frame = " (frame " + std::to_string(index) + " of " + name() + ")";
    if (!fs::is_regular_file(file)) throw std::runtime_error("image file not found: " + file.string() + frame);
    cv::Mat image = cv::imread(file.string(), mode == ImageMode::Grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (image.empty()) throw std::runtime_error("cannot decode image " + file.string() + frame);
    return image;
  }

  std::vector<fs::path> images_;
};

}  // namespace

std::unique_ptr<Sequence> make_image_list_sequence(SequenceInfo info, std::vector<fs::path> images) {
  if (images.size() != info.stamps.size()) throw std::logic_error("one image per stamp expected");
  info.missing.clear();
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!fs::is_regular_file(images[i])) info.missing.push_back({i, images[i]});
  }
  return std::make_unique<ImageListSequence>(std::move(info), std::move(images));
}

}  // namespace kazeslam::io::detail
