// EuRoC MAV folders: cam0's list and images, sensor.yaml, the ground-truth state, and their errors.
#include <string>

#include <gtest/gtest.h>

#include "io/sequence_files.hpp"
#include "support/exception_message.hpp"
#include "kazeslam/io/euroc.hpp"
#include "kazeslam/io/sequence.hpp"

namespace kazeslam::io {
namespace {

namespace fs = std::filesystem;
using kazeslam::test::message_of;
using test::level_of;
using test::SequenceFiles;

using EurocSequence = SequenceFiles;

TEST_F(EurocSequence, ReadsImagesCalibrationAndGroundTruth) {
  const fs::path folder = write_euroc_folder("MH_01_easy", 3);
  const auto sequence = open_euroc_sequence(folder);
  EXPECT_EQ(sequence->layout(), SequenceLayout::Euroc);
  EXPECT_EQ(sequence->name(), "MH_01_easy");
  ASSERT_EQ(sequence->size(), 3u);
  EXPECT_NEAR(sequence->timestamp(0), 1403636579.763555584, 1e-6);
  // A double holds stamps of this epoch to about 0.2 us.
  EXPECT_NEAR(sequence->timestamp(2) - sequence->timestamp(0), 0.1, 1e-6);
  EXPECT_NEAR(sequence->rate(), 20.0, 1e-3);
  EXPECT_EQ(sequence->frame_description(1),
            (folder / "mav0" / "cam0" / "data" / "1403636579813555584.png").string());
  EXPECT_EQ(sequence->load(2).at<uchar>(0, 0), level_of(2));

  ASSERT_NE(sequence->calibration(), nullptr);
  const Calibration& c = *sequence->calibration();
  EXPECT_EQ(c.camera_matrix(), cv::Matx33d(458.654, 0, 367.215, 0, 457.296, 248.375, 0, 0, 1));
  EXPECT_EQ(c.distortion(), (cv::Vec<double, 5>(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0)));
  EXPECT_EQ(c.width, 752);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.fps, 20.0);
  EXPECT_EQ(sequence->calibration_source(), (folder / "mav0" / "cam0" / "sensor.yaml").string());

  ASSERT_NE(sequence->ground_truth(), nullptr);
  const eval::Trajectory& truth = *sequence->ground_truth();
  ASSERT_EQ(truth.size(), 3u);
  EXPECT_EQ(truth[1].stamp, sequence->timestamp(1));
  EXPECT_NEAR(truth[1].position.x(), 4.788319, 1e-12);
  // The file's (w, x, y, z) = (0, 1, 0, 0) is a half turn about x.
  EXPECT_EQ(truth[1].orientation.coeffs(), Eigen::Vector4d(1, 0, 0, 0));
}

// The plain norm of such a quaternion overflowed, and it read as zero (as in TUM files, where the fuzz
// target tests/fuzz/fuzz_tum_trajectory.cpp found it).
TEST_F(EurocSequence, GroundTruthQuaternionsWithHugeComponentsNormaliseToTheirDirection) {
  const eval::Trajectory truth = read_euroc_ground_truth(write_text("huge.csv", "#t\n1,0,0,0,0,1e200,0,0\n"));
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_EQ(truth[0].orientation.coeffs(), Eigen::Vector4d(1, 0, 0, 0));
}

TEST_F(EurocSequence, GroundTruthIsOptionalAndMissingImagesAreListed) {
  const fs::path folder = write_euroc_folder("V1_01_easy", 2);
  fs::remove_all(folder / "mav0" / "state_groundtruth_estimate0");
  const fs::path gone = folder / "mav0" / "cam0" / "data" / "1403636579763555584.png";
  fs::remove(gone);
  const auto sequence = open_euroc_sequence(folder);
  EXPECT_EQ(sequence->ground_truth(), nullptr);
  ASSERT_EQ(sequence->missing_frames().size(), 1u);
  EXPECT_EQ(sequence->missing_frames()[0].index, 0u);
  EXPECT_NE(message_of([&] { sequence->load(0); }).find(gone.string()), std::string::npos);
}

TEST_F(EurocSequence, WithoutSensorYamlTheCallerMustGiveACalibration) {
  const fs::path folder = write_euroc_folder("V1_01_easy", 1);
  fs::remove(folder / "mav0" / "cam0" / "sensor.yaml");
  EXPECT_NE(message_of([&] { open_euroc_sequence(folder); }).find("no calibration for"), std::string::npos);
  SequenceOptions options;
  options.calibration = calibration_preset("fr1");
  EXPECT_EQ(open_euroc_sequence(folder, options)->calibration_source(), "caller");
}

TEST_F(EurocSequence, NotAnEurocFolder) {
  EXPECT_NE(message_of([&] { open_euroc_sequence(dir_); }).find("no mav0/cam0/data.csv"), std::string::npos);
}

struct BadCsv {
  const char* name;
  const char* file;     // under mav0/
  const char* content;  // the bad line is always line 3
  const char* message;  // part of the expected message, after "FILE:3: "
};

class EurocCsvErrors : public SequenceFiles, public ::testing::WithParamInterface<BadCsv> {};

TEST_P(EurocCsvErrors, NameFileAndLine) {
  const BadCsv& bad = GetParam();
  const fs::path folder = write_euroc_folder("MH_01_easy", 2);
  const fs::path file = write_text(fs::path("MH_01_easy") / "mav0" / bad.file, bad.content);
  const std::string message = message_of([&] { open_euroc_sequence(folder); });
  EXPECT_NE(message.find(file.string() + ":3: " + bad.message), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, EurocCsvErrors,
    ::testing::Values(
        BadCsv{"ListShortLine", "cam0/data.csv", "#timestamp [ns],filename\n1,1.png\n2\n",
               "expected `timestamp [ns],filename`, found 1 fields"},
        BadCsv{"ListFractionalStamp", "cam0/data.csv", "#timestamp [ns],filename\n1,1.png\n2.5,2.png\n",
               "not a number: '2.5' (timestamp [ns])"},
        BadCsv{"ListGoesBack", "cam0/data.csv", "#timestamp [ns],filename\n2000000000,a.png\n1000000000,b.png\n",
               "stamp 1 does not follow stamp 2 of line 2"},
        BadCsv{"ListDuplicate", "cam0/data.csv", "#timestamp [ns],filename\n1000000000,a.png\n1000000000,b.png\n",
               "duplicate stamp 1 (also on line 2)"},
        BadCsv{"TruthShortLine", "state_groundtruth_estimate0/data.csv", "#t\n1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0\n",
               "expected at least 8 values (timestamp [ns], p x y z, q w x y z), found 7"},
        BadCsv{"TruthBadNumber", "state_groundtruth_estimate0/data.csv", "#t\n1,0,0,0,1,0,0,0\n2,0,zero,0,1,0,0,0\n",
               "not a number: 'zero' (p_y)"},
        BadCsv{"TruthEmptyField", "state_groundtruth_estimate0/data.csv",
               "#t\n1,0,0,0,1,0,0,0,9\n2,0,,0,1,0,0,0,9\n", "not a number: '' (p_y)"},
        BadCsv{"TruthZeroQuaternion", "state_groundtruth_estimate0/data.csv",
               "#t\n1,0,0,0,1,0,0,0\n2,0,0,0,0,0,0,0\n", "zero-norm quaternion"},
        BadCsv{"TruthGoesBack", "state_groundtruth_estimate0/data.csv",
               "#t\n2000000000,0,0,0,1,0,0,0\n1000000000,0,0,0,1,0,0,0\n",
               "stamp 1 does not follow stamp 2 of line 2"}),
    [](const auto& test_case) { return std::string(test_case.param.name); });

struct BadSensor {
  const char* name;
  const char* replace;  // a line of EuRoC's sensor.yaml ...
  const char* with;     // ... and what stands there instead
  const char* message;  // part of the expected message, after "FILE"
};

class EurocSensorErrors : public SequenceFiles, public ::testing::WithParamInterface<BadSensor> {};

TEST_P(EurocSensorErrors, NameFileLineAndKey) {
  const BadSensor& bad = GetParam();
  std::string content = test::kEurocSensorYaml;
  const std::size_t at = content.find(bad.replace);
  ASSERT_NE(at, std::string::npos) << bad.replace;
  content.replace(at, std::string(bad.replace).size(), bad.with);
  const fs::path path = write_text("sensor.yaml", content);
  const std::string message = message_of([&] { read_euroc_camera(path); });
  EXPECT_NE(message.find(path.string() + bad.message), std::string::npos) << message;
}

// In EuRoC's file rate_hz is on line 16, resolution 17, camera_model 18, intrinsics 19, distortion_model 20
// and distortion_coefficients 21.
INSTANTIATE_TEST_SUITE_P(
    Cases, EurocSensorErrors,
    ::testing::Values(
        BadSensor{"MissingKey", "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n", "",
                  ": missing key intrinsics"},
        BadSensor{"ShortIntrinsics", "[458.654, 457.296, 367.215, 248.375]", "[458.654, 457.296, 367.215]",
                  ":19: intrinsics: expected 4 numbers [fu, fv, cu, cv], found 3"},
        BadSensor{"NotAList", "resolution: [752, 480]", "resolution: 752x480",
                  ":17: resolution: expected 2 numbers [width, height], found '752x480'"},
        BadSensor{"BadNumber", "[458.654, 457.296,", "[458.654, abc,", ":19: intrinsics: not a number: 'abc'"},
        BadSensor{"NegativeFocalLength", "[458.654, 457.296,", "[-458.654, 457.296,",
                  ":19: intrinsics: fx must be positive (got -458.654)"},
        BadSensor{"ZeroRate", "rate_hz: 20", "rate_hz: 0", ":16: rate_hz: fps must be positive (got 0)"},
        BadSensor{"FractionalWidth", "[752, 480]", "[752.5, 480]", ":17: resolution: width is not an integer"},
        BadSensor{"Equidistant", "distortion_model: radial-tangential", "distortion_model: equidistant",
                  ":20: distortion_model: 'equidistant' is not supported (only radial-tangential)"},
        BadSensor{"Omnidirectional", "camera_model: pinhole", "camera_model: omni",
                  ":18: camera_model: 'omni' is not supported (only pinhole)"},
        BadSensor{"UnclosedList", "0.00019359, 1.76187114e-05]", "0.00019359, 1.76187114e-05",
                  ":21: distortion_coefficients: list not closed with ']'"},
        BadSensor{"GivenTwice", "rate_hz: 20", "rate_hz: 20\nrate_hz: 30",
                  ":17: rate_hz given twice (also on line 16)"}),
    [](const auto& test_case) { return std::string(test_case.param.name); });

TEST_F(EurocSequence, SensorYamlListsMaySpanLinesAndTakeAFifthCoefficient) {
  std::string content = test::kEurocSensorYaml;
  const std::string old_line = "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]";
  content.replace(content.find(old_line), old_line.size(),
                  "distortion_coefficients: [-0.28340811, 0.07395907, # k1, k2\n    0.00019359, 1.76187114e-05, 0.5]");
  const Calibration c = read_euroc_camera(write_text("sensor.yaml", content));
  EXPECT_EQ(c.distortion(), (cv::Vec<double, 5>(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.5)));
}

}  // namespace
}  // namespace kazeslam::io
