// Video files through cv::VideoCapture, decoded forwards on demand.
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "io/sequence_readers.hpp"

namespace kazeslam::io {

namespace fs = std::filesystem;

namespace {

cv::Mat convert(const cv::Mat& frame, ImageMode mode) {
  const int channels = frame.channels();
  if (mode == ImageMode::Grey && channels == 1) return frame;
  if (mode == ImageMode::Colour && channels == 3) return frame;
  cv::Mat converted;
  const int code = mode == ImageMode::Grey ? (channels == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY)
                                           : (channels == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
  cv::cvtColor(frame, converted, code);
  return converted;
}

cv::VideoCapture open_capture(const fs::path& file) {
  cv::VideoCapture capture(file.string());
  if (!capture.isOpened()) {
    throw std::runtime_error("cannot open video " + file.string() + " (no OpenCV backend reads it)");
  }
  return capture;
}

class VideoSequence final : public Sequence {
 public:
  VideoSequence(SequenceInfo info, fs::path file) : Sequence(std::move(info)), file_(std::move(file)) {}

  std::string frame_description(std::size_t index) const override {
    check_index(index);
    return file_.string() + " frame " + std::to_string(index);
  }

 private:
  cv::Mat read_image(std::size_t index, ImageMode mode) override {
    // Seeking with CAP_PROP_POS_FRAMES lands on key frames with some backends, so going back starts over.
    if (!capture_.isOpened() || index < next_index_) {
      capture_ = open_capture(file_);
      next_index_ = 0;
    }
    while (next_index_ < index) {
      if (!capture_.grab()) fail(next_index_);
      ++next_index_;
    }
    cv::Mat frame;
    if (!capture_.read(frame) || frame.empty()) fail(index);
    ++next_index_;
    return convert(frame, mode);
  }

  [[noreturn]] void fail(std::size_t index) {
    capture_.release();  // the decoder's position is unknown now; the next load reopens
    throw std::runtime_error("cannot decode frame " + std::to_string(index) + " of video " + file_.string());
  }

  fs::path file_;
  cv::VideoCapture capture_;
  std::size_t next_index_ = 0;
};

bool strictly_increasing(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || (i > 0 && !(values[i] > values[i - 1]))) return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<Sequence> open_video(const fs::path& file, const SequenceOptions& options) {
  if (!fs::is_regular_file(file)) throw std::runtime_error("video not found: " + file.string());
  cv::VideoCapture capture = open_capture(file);
  std::vector<double> positions_ms;
  while (capture.grab()) positions_ms.push_back(capture.get(cv::CAP_PROP_POS_MSEC));
  if (positions_ms.empty()) throw std::runtime_error("video " + file.string() + " holds no decodable frames");

  SequenceInfo info;
  info.layout = SequenceLayout::Video;
  info.path = file;
  info.name = file.stem().string();
  const double container_fps = capture.get(cv::CAP_PROP_FPS);
  if (options.fps) {
    info.stamps = detail::stamps_at_rate(positions_ms.size(), detail::checked_frame_rate(*options.fps, file));
  } else if (strictly_increasing(positions_ms)) {
    for (double ms : positions_ms) info.stamps.push_back(ms * 1e-3);
  } else if (std::isfinite(container_fps) && container_fps > 0.0) {
    info.stamps = detail::stamps_at_rate(positions_ms.size(), container_fps);
  } else {
    throw std::runtime_error("cannot stamp the frames of " + file.string() +
                             ": the file gives neither frame positions nor a frame rate (give a frame rate)");
  }
  detail::settle_calibration(
      info, options, [] { return std::optional<detail::SourcedCalibration>(); }, "a video file carries none");
  return std::make_unique<VideoSequence>(std::move(info), file);
}

}  // namespace kazeslam::io
