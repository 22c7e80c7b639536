// Folders of images (natural name order, stamps from a frame rate) and video files (decoded on demand).
#include <string>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "io/sequence_files.hpp"
#include "support/exception_message.hpp"
#include "kazeslam/io/sequence.hpp"

namespace kazeslam::io {
namespace {

namespace fs = std::filesystem;
using kazeslam::test::message_of;
using test::level_of;
using test::SequenceFiles;

using ImageFolder = SequenceFiles;

SequenceOptions at_fps(double fps) {
  SequenceOptions options;
  options.fps = fps;
  options.calibration = calibration_preset("fr3");
  return options;
}

TEST_F(ImageFolder, SortsNumbersByValueAndStampsByRate) {
  write_frame("frames/frame10.png", 2);
  write_frame("frames/frame2.png", 1);
  write_frame("frames/frame1.jpg", 0);
  write_text("frames/notes.txt", "not an image");
  const auto sequence = open_image_folder(dir_ / "frames", at_fps(10.0));
  EXPECT_EQ(sequence->layout(), SequenceLayout::ImageFolder);
  EXPECT_EQ(sequence->name(), "frames");
  ASSERT_EQ(sequence->size(), 3u);
  EXPECT_EQ(sequence->frame_description(0), (dir_ / "frames" / "frame1.jpg").string());
  EXPECT_EQ(sequence->frame_description(2), (dir_ / "frames" / "frame10.png").string());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(sequence->timestamp(i), static_cast<double>(i) / 10.0);
    EXPECT_NEAR(sequence->load(i).at<uchar>(0, 0), level_of(i), 2);  // the JPEG is not exact
  }
  EXPECT_DOUBLE_EQ(sequence->rate(), 10.0);
  EXPECT_EQ(sequence->ground_truth(), nullptr);
  EXPECT_EQ(sequence->calibration_source(), "caller");
}

TEST_F(ImageFolder, LeadingZerosAndPrefixesKeepAStrictOrder) {
  for (const char* name : {"b.png", "a10.png", "a01.png", "a1.png", "a.png", "a2b.png"}) write_frame(name, 0);
  const auto sequence = open_image_folder(dir_, at_fps(1.0));
  std::vector<std::string> order;
  for (std::size_t i = 0; i < sequence->size(); ++i) {
    order.push_back(fs::path(sequence->frame_description(i)).filename().string());
  }
  EXPECT_EQ(order, (std::vector<std::string>{"a.png", "a01.png", "a1.png", "a2b.png", "a10.png", "b.png"}));
}

TEST_F(ImageFolder, FrameRateComesFromTheOptionsOrTheCalibration) {
  write_frame("0.png", 0);
  write_frame("1.png", 1);
  SequenceOptions options;
  EXPECT_NE(message_of([&] { open_image_folder(dir_, options); }).find("needs a frame rate"), std::string::npos);
  options.calibration = calibration_preset("fr1");
  EXPECT_DOUBLE_EQ(open_image_folder(dir_, options)->timestamp(1), 1.0 / 30.0);
  options.fps = -5.0;
  EXPECT_NE(message_of([&] { open_image_folder(dir_, options); }).find("must be positive"), std::string::npos);
}

TEST_F(ImageFolder, NeedsACalibrationUnlessInspecting) {
  write_frame("0.png", 0);
  SequenceOptions options;
  options.fps = 30.0;
  EXPECT_NE(message_of([&] { open_image_folder(dir_, options); }).find("no calibration for"), std::string::npos);
  options.require_calibration = false;
  EXPECT_EQ(open_image_folder(dir_, options)->calibration(), nullptr);
}

TEST_F(ImageFolder, EmptyFolderIsAnError) {
  EXPECT_NE(message_of([&] { open_image_folder(dir_, at_fps(30.0)); }).find("no images in " + dir_.string()),
            std::string::npos);
}

class VideoFile : public SequenceFiles {
 protected:
  // Six frames at 25 Hz, MJPG in AVI; false (the test skips) when this OpenCV cannot write them.
  bool write_video(const fs::path& path) const {
    cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                           cv::Size(test::kFrameWidth, test::kFrameHeight));
    if (!writer.isOpened()) return false;
    for (std::size_t i = 0; i < kFrames; ++i) writer.write(test::frame_image(i));
    return true;
  }

  static constexpr std::size_t kFrames = 6;
};

TEST_F(VideoFile, CountsStampsAndDecodesInAnyOrder) {
  const fs::path path = dir_ / "walk.avi";
  if (!write_video(path)) GTEST_SKIP() << "skipped: cv::VideoWriter cannot write MJPG/AVI here";
  SequenceOptions options;
  options.require_calibration = false;
  const auto sequence = open_video(path, options);
  EXPECT_EQ(sequence->layout(), SequenceLayout::Video);
  EXPECT_EQ(sequence->name(), "walk");
  ASSERT_EQ(sequence->size(), kFrames);
  for (std::size_t i = 0; i < kFrames; ++i) EXPECT_NEAR(sequence->timestamp(i), static_cast<double>(i) / 25.0, 1e-6);
  EXPECT_EQ(sequence->frame_description(3), path.string() + " frame 3");

  // Forwards with a skip, then back (a reopen), then the same frame again.
  for (const std::size_t i : {std::size_t{1}, std::size_t{4}, std::size_t{2}, std::size_t{2}, std::size_t{5}}) {
    const cv::Mat grey = sequence->load(i);
    ASSERT_EQ(grey.type(), CV_8UC1);
    EXPECT_EQ(grey.size(), cv::Size(test::kFrameWidth, test::kFrameHeight));
    EXPECT_NEAR(cv::mean(grey)[0], level_of(i), 4.0) << "frame " << i;
  }
  const cv::Mat colour = sequence->load(0, ImageMode::Colour);
  EXPECT_EQ(colour.type(), CV_8UC3);
  EXPECT_NEAR(cv::mean(colour)[1], level_of(0), 4.0);
}

TEST_F(VideoFile, FrameRateOptionReplacesTheFilesTiming) {
  const fs::path path = dir_ / "walk.avi";
  if (!write_video(path)) GTEST_SKIP() << "skipped: cv::VideoWriter cannot write MJPG/AVI here";
  SequenceOptions options = at_fps(10.0);
  const auto sequence = open_video(path, options);
  EXPECT_DOUBLE_EQ(sequence->timestamp(5), 0.5);
  EXPECT_DOUBLE_EQ(sequence->rate(), 10.0);
}

TEST_F(VideoFile, UnreadableOrMissingFileIsNamed) {
  const fs::path garbage = write_text("garbage.avi", "this is not a video");
  const std::string message = message_of([&] { open_video(garbage, at_fps(30.0)); });
  EXPECT_NE(message.find(garbage.string()), std::string::npos) << message;
  const fs::path missing = dir_ / "missing.avi";
  EXPECT_EQ(message_of([&] { open_video(missing); }), "video not found: " + missing.string());
}

}  // namespace
}  // namespace kazeslam::io
