// The first 37 frames of TUM's freiburg1_xyz from the shared data, as the SLAM runs will read them.
#include <gtest/gtest.h>

#include "kazeslam/io/sequence.hpp"
#include "support/test_data.hpp"

namespace kazeslam::io {
namespace {

TEST(TumSharedData, Freiburg1XyzFirst37) {
  const std::filesystem::path folder = kazeslam::test::shared_dir() / "data/tum/rgbd_dataset_freiburg1_xyz_first37";
  if (!std::filesystem::is_regular_file(folder / "rgb.txt")) {
    GTEST_SKIP() << "skipped: test data not found at " << folder.string() << " (set -DKAZESLAM_SHARED_DIR)";
  }
  const auto sequence = open_sequence(folder);
  EXPECT_EQ(sequence->layout(), SequenceLayout::TumRgbList);
  ASSERT_EQ(sequence->size(), 37u);
  for (std::size_t i = 1; i < sequence->size(); ++i) EXPECT_GT(sequence->timestamp(i), sequence->timestamp(i - 1));
  EXPECT_DOUBLE_EQ(sequence->timestamp(0), 1305031102.175304);
  EXPECT_TRUE(sequence->missing_frames().empty());

  const cv::Mat first = sequence->load(0);
  EXPECT_EQ(first.size(), cv::Size(640, 480));
  EXPECT_EQ(first.type(), CV_8UC1);

  ASSERT_NE(sequence->ground_truth(), nullptr);
  EXPECT_FALSE(sequence->ground_truth()->empty());
  ASSERT_NE(sequence->calibration(), nullptr);
  EXPECT_EQ(*sequence->calibration(), calibration_preset("fr1"));
  EXPECT_EQ(sequence->calibration_source(), "preset fr1 (from the folder name)");
}

}  // namespace
}  // namespace kazeslam::io
