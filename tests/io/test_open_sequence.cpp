// open_sequence(): the layout decides the reader; anything else is an error that says what was expected.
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
using test::SequenceFiles;

using OpenSequence = SequenceFiles;

SequenceOptions inspect_at(double fps) {
  SequenceOptions options;
  options.fps = fps;
  options.require_calibration = false;
  return options;
}

TEST_F(OpenSequence, PicksTheReaderFromTheLayout) {
  const auto layout_at = [&](const fs::path& path) { return open_sequence(path, inspect_at(30.0))->layout(); };
  EXPECT_EQ(layout_at(write_tum_folder("rgbd_dataset_freiburg1_xyz", 2)), SequenceLayout::TumRgbList);
  EXPECT_EQ(layout_at(write_tum_folder("rgbd_dataset_freiburg1_rpy", 2, /*rgb_list=*/false)),
            SequenceLayout::TumAssociations);
  EXPECT_EQ(layout_at(dir_ / "rgbd_dataset_freiburg1_xyz" / "rgb.txt"), SequenceLayout::TumRgbList);
  EXPECT_EQ(layout_at(write_euroc_folder("MH_01_easy", 2)), SequenceLayout::Euroc);
  // The images of a TUM folder, on their own, are a folder of images.
  EXPECT_EQ(layout_at(dir_ / "rgbd_dataset_freiburg1_xyz" / "rgb"), SequenceLayout::ImageFolder);

  const fs::path video = dir_ / "clip.avi";
  cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                         cv::Size(test::kFrameWidth, test::kFrameHeight));
  if (!writer.isOpened()) GTEST_SKIP() << "skipped (video part): cv::VideoWriter cannot write MJPG/AVI here";
  writer.write(test::frame_image(0));
  writer.release();
  EXPECT_EQ(layout_at(video), SequenceLayout::Video);
}

TEST_F(OpenSequence, UnknownLayoutSaysWhatWasExpected) {
  fs::create_directories(dir_ / "empty");
  for (const fs::path& path : {dir_ / "empty", write_text("poses.csv", "1,2,3\n")}) {
    const std::string message = message_of([&] { open_sequence(path); });
    EXPECT_EQ(message.rfind("unknown sequence layout: " + path.string() + " (expected a TUM RGB-D folder", 0), 0u)
        << message;
  }
  const fs::path missing = dir_ / "nowhere";
  EXPECT_EQ(message_of([&] { open_sequence(missing); }), "sequence not found: " + missing.string());
}

TEST(SequenceLayoutNames, AreStable) {
  EXPECT_EQ(layout_name(SequenceLayout::TumRgbList), "tum-rgb");
  EXPECT_EQ(layout_name(SequenceLayout::TumAssociations), "tum-associations");
  EXPECT_EQ(layout_name(SequenceLayout::Euroc), "euroc");
  EXPECT_EQ(layout_name(SequenceLayout::ImageFolder), "image-folder");
  EXPECT_EQ(layout_name(SequenceLayout::Video), "video");
}

}  // namespace
}  // namespace kazeslam::io
