// TUM RGB-D folders: both list variants, ground truth, the calibration rule, missing and broken frames, and
// the file:line of every bad line.
#include <string>

#include <gtest/gtest.h>

#include "io/sequence_files.hpp"
#include "support/exception_message.hpp"
#include "kazeslam/io/sequence.hpp"

namespace kazeslam::io {
namespace {

namespace fs = std::filesystem;
using kazeslam::test::message_of;
using test::level_of;
using test::SequenceFiles;

using TumSequence = SequenceFiles;

TEST_F(TumSequence, ReadsTheRgbList) {
  const fs::path folder = write_tum_folder("rgbd_dataset_freiburg2_desk", 3);
  const auto sequence = open_tum_sequence(folder);
  EXPECT_EQ(sequence->layout(), SequenceLayout::TumRgbList);
  EXPECT_EQ(sequence->name(), "rgbd_dataset_freiburg2_desk");
  ASSERT_EQ(sequence->size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(sequence->timestamp(i), std::stod(tum_stamp(i)));
    EXPECT_EQ(sequence->frame_description(i), (folder / "rgb" / (tum_stamp(i) + ".png")).string());
  }
  EXPECT_NEAR(sequence->duration(), 2.0 / 30.0, 1e-6);
  EXPECT_NEAR(sequence->rate(), 30.0, 1e-2);
  EXPECT_TRUE(sequence->missing_frames().empty());
  ASSERT_NE(sequence->ground_truth(), nullptr);
  EXPECT_EQ(sequence->ground_truth()->size(), 12u);
  ASSERT_NE(sequence->calibration(), nullptr);
  EXPECT_EQ(*sequence->calibration(), calibration_preset("fr2"));
  EXPECT_EQ(sequence->calibration_source(), "preset fr2 (from the folder name)");

  const cv::Mat grey = sequence->load(1);
  EXPECT_EQ(grey.type(), CV_8UC1);
  EXPECT_EQ(grey.size(), cv::Size(test::kFrameWidth, test::kFrameHeight));
  EXPECT_EQ(grey.at<uchar>(0, 0), level_of(1));
  EXPECT_EQ(sequence->load(2, ImageMode::Colour).type(), CV_8UC3);
  EXPECT_THROW(sequence->load(3), std::out_of_range);
}

TEST_F(TumSequence, ReadsTheAssociationsVariantsRgbColumns) {
  const fs::path folder = write_tum_folder("rgbd_dataset_freiburg1_xyz", 2, /*rgb_list=*/false);
  const auto sequence = open_tum_sequence(folder);
  EXPECT_EQ(sequence->layout(), SequenceLayout::TumAssociations);
  ASSERT_EQ(sequence->size(), 2u);
  EXPECT_EQ(sequence->frame_description(1), (folder / "rgb" / (tum_stamp(1) + ".png")).string());
  EXPECT_EQ(sequence->load(1).at<uchar>(0, 0), level_of(1));
  EXPECT_EQ(*sequence->calibration(), calibration_preset("fr1"));
}

TEST_F(TumSequence, ListFileCanBeGivenDirectly) {
  const fs::path folder = write_tum_folder("rgbd_dataset_freiburg3_office", 2);
  fs::rename(folder / "rgb.txt", folder / "associate.txt");
  // The variant follows the columns, not the file's name.
  const auto sequence = open_tum_sequence(folder / "associate.txt");
  EXPECT_EQ(sequence->layout(), SequenceLayout::TumRgbList);
  EXPECT_EQ(sequence->size(), 2u);
  EXPECT_NE(sequence->ground_truth(), nullptr);
  EXPECT_EQ(*sequence->calibration(), calibration_preset("fr3"));
}

TEST_F(TumSequence, FolderYamlBeatsTheFolderNameAndTheCallerBeatsBoth) {
  const fs::path folder = write_tum_folder("rgbd_dataset_freiburg1_desk", 1);
  Calibration own = calibration_preset("fr1");
  own.fx = 500.0;
  write_calibration_yaml(folder / "calibration.yaml", own);
  const auto from_yaml = open_tum_sequence(folder);
  EXPECT_EQ(*from_yaml->calibration(), own);
  EXPECT_EQ(from_yaml->calibration_source(), (folder / "calibration.yaml").string());

  SequenceOptions options;
  options.calibration = calibration_preset("fr3");
  const auto from_caller = open_tum_sequence(folder, options);
  EXPECT_EQ(*from_caller->calibration(), calibration_preset("fr3"));
  EXPECT_EQ(from_caller->calibration_source(), "caller");

  options.calibration->fx = -1.0;
  EXPECT_NE(message_of([&] { open_tum_sequence(folder, options); }).find("fx must be positive"), std::string::npos);
}

TEST_F(TumSequence, WithoutAnyCalibrationTheCallerMustGiveOne) {
  const fs::path folder = write_tum_folder("my_recording", 1);
  const std::string message = message_of([&] { open_tum_sequence(folder); });
  EXPECT_NE(message.find("no calibration for " + folder.string()), std::string::npos) << message;

  SequenceOptions inspect;
  inspect.require_calibration = false;
  const auto sequence = open_tum_sequence(folder, inspect);
  EXPECT_EQ(sequence->calibration(), nullptr);
  EXPECT_EQ(sequence->calibration_source(), "none");
}

TEST_F(TumSequence, MissingImagesAreListedAndFailOnlyWhenLoaded) {
  const fs::path folder = write_tum_folder("rgbd_dataset_freiburg1_xyz", 3);
  const fs::path gone = folder / "rgb" / (tum_stamp(1) + ".png");
  fs::remove(gone);
  const auto sequence = open_tum_sequence(folder);
  ASSERT_EQ(sequence->size(), 3u);
  ASSERT_EQ(sequence->missing_frames().size(), 1u);
  EXPECT_EQ(sequence->missing_frames()[0].index, 1u);
  EXPECT_EQ(sequence->missing_frames()[0].path, gone);

  EXPECT_NE(message_of([&] { sequence->load(1); }).find("image file not found: " + gone.string()), std::string::npos);
  const FrameLoad skipped = sequence->try_load(1);
  EXPECT_FALSE(skipped);
  EXPECT_NE(skipped.error.find(gone.string()), std::string::npos) << skipped.error;
  const FrameLoad loaded = sequence->try_load(2);
  EXPECT_TRUE(loaded);
  EXPECT_TRUE(loaded.error.empty());
  EXPECT_EQ(loaded.image.at<uchar>(0, 0), level_of(2));
}

// A file name beyond the system's limit made the look-up throw a bare filesystem error while the list was
// opened (found by tests/fuzz/fuzz_image_lists.cpp); such a frame is missing like any other.
TEST_F(TumSequence, ImagePathsTooLongToLookUpAreMissingFrames) {
  const std::string long_name = std::string(300, 'x') + ".png";
  const fs::path folder = dir_ / "rgbd_dataset_freiburg1_xyz";
  write_text(folder.filename() / "rgb.txt", "1.0 rgb/" + long_name + "\n");
  const auto sequence = open_tum_sequence(folder);
  ASSERT_EQ(sequence->missing_frames().size(), 1u);
  EXPECT_EQ(sequence->missing_frames()[0].path, folder / "rgb" / long_name);
  const FrameLoad frame = sequence->try_load(0);
  EXPECT_FALSE(frame);
  EXPECT_NE(frame.error.find("image file not found: " + (folder / "rgb" / long_name).string()), std::string::npos)
      << frame.error;
}

TEST_F(TumSequence, UndecodableImageFailsOnLoadWithItsName) {
  const fs::path folder = write_tum_folder("rgbd_dataset_freiburg1_xyz", 2);
  const fs::path broken = write_text(fs::path("rgbd_dataset_freiburg1_xyz") / "rgb" / (tum_stamp(0) + ".png"),
                                     "not a png");
  const auto sequence = open_tum_sequence(folder);
  EXPECT_TRUE(sequence->missing_frames().empty());  // present, only unreadable
  EXPECT_NE(message_of([&] { sequence->load(0, ImageMode::Colour); }).find("cannot decode image " + broken.string()),
            std::string::npos);
  EXPECT_FALSE(sequence->try_load(0));
}

TEST_F(TumSequence, BadGroundTruthNamesItsLine) {
  const fs::path folder = write_tum_folder("rgbd_dataset_freiburg1_xyz", 1);
  write_text(fs::path("rgbd_dataset_freiburg1_xyz") / "groundtruth.txt", "# gt\n1.0 0 0 0 0 0 0\n");
  const std::string message = message_of([&] { open_tum_sequence(folder); });
  EXPECT_NE(message.find((folder / "groundtruth.txt").string() + ":2:"), std::string::npos) << message;
}

TEST_F(TumSequence, EmptyListAndMissingFolderAreErrors) {
  write_text("rgbd_dataset_freiburg1_xyz/rgb.txt", "# nothing yet\n");
  EXPECT_NE(message_of([&] { open_tum_sequence(dir_ / "rgbd_dataset_freiburg1_xyz"); }).find("no frames listed in"),
            std::string::npos);
  EXPECT_NE(message_of([&] { open_tum_sequence(dir_ / "elsewhere"); }).find("not a TUM RGB-D folder"),
            std::string::npos);
}

struct BadList {
  const char* name;
  const char* file;     // rgb.txt or associations.txt
  const char* content;  // the bad line is always line 3
  const char* message;  // part of the expected message, after "FILE:3: "
};

class TumListErrors : public SequenceFiles, public ::testing::WithParamInterface<BadList> {};

TEST_P(TumListErrors, NameFileAndLine) {
  const BadList& bad = GetParam();
  const fs::path list = write_text(fs::path("rgbd_dataset_freiburg1_xyz") / bad.file, bad.content);
  const std::string message = message_of([&] { open_tum_sequence(list.parent_path()); });
  EXPECT_NE(message.find(list.string() + ":3: " + bad.message), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TumListErrors,
    ::testing::Values(
        BadList{"ExtraField", "rgb.txt", "# list\n1.0 rgb/a.png\n2.0 rgb/b.png oops\n",
                "expected 2 fields as on line 2, found 3"},
        BadList{"ShortLine", "rgb.txt", "# list\n1.0 rgb/a.png\n2.0\n", "expected 2 fields as on line 2, found 1"},
        BadList{"FirstLineOfNoKnownShape", "rgb.txt", "# list\n\n1.0 rgb/a.png 2.0\n",
                "expected `timestamp filename` (rgb.txt) or `t_rgb rgb t_depth depth` (associations), found 3"},
        BadList{"NotANumber", "rgb.txt", "# list\n1.0 rgb/a.png\nabc rgb/b.png\n",
                "not a number: 'abc' (timestamp)"},
        BadList{"NonFinite", "rgb.txt", "# list\n1.0 rgb/a.png\nnan rgb/b.png\n",
                "non-finite value: 'nan' (timestamp)"},
        BadList{"GoesBack", "rgb.txt", "# list\n2.0 rgb/a.png\n1.5 rgb/b.png\n",
                "stamp 1.5 does not follow stamp 2 of line 2"},
        BadList{"Duplicate", "rgb.txt", "# list\n2.0 rgb/a.png\n2.0 rgb/b.png\n", "duplicate stamp 2 (also on line 2)"},
        BadList{"AssociationShort", "associations.txt", "# a\n1.0 rgb/a.png 1.01 depth/a.png\n2.0 rgb/b.png\n",
                "expected 4 fields as on line 2, found 2"},
        BadList{"AssociationBadDepthStamp", "associations.txt",
                "# a\n1.0 rgb/a.png 1.01 depth/a.png\n2.0 rgb/b.png x depth/b.png\n",
                "not a number: 'x' (depth timestamp)"}),
    [](const auto& test_case) { return std::string(test_case.param.name); });

}  // namespace
}  // namespace kazeslam::io
