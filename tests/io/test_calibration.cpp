// Calibration: the TUM presets, OpenCV matrices, the ORB-SLAM YAML layout and its error messages.
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "io/sequence_files.hpp"
#include "support/exception_message.hpp"
#include "kazeslam/io/calibration.hpp"

namespace kazeslam::io {
namespace {

namespace fs = std::filesystem;
using kazeslam::test::message_of;
using test::SequenceFiles;

TEST(CalibrationPresets, HoldTheTumCameras) {
  const Calibration fr1 = calibration_preset("fr1");
  EXPECT_EQ(fr1.fx, 517.306408);
  EXPECT_EQ(fr1.fy, 516.469215);
  EXPECT_EQ(fr1.cx, 318.643040);
  EXPECT_EQ(fr1.cy, 255.313989);
  EXPECT_EQ(fr1.distortion(), (cv::Vec<double, 5>(0.262383, -0.953104, -0.005358, 0.002628, 1.163314)));

  const Calibration fr2 = calibration_preset("fr2");
  EXPECT_EQ(fr2.camera_matrix(), cv::Matx33d(520.908620, 0, 325.141442, 0, 521.007327, 249.701764, 0, 0, 1));
  EXPECT_EQ(fr2.distortion(), (cv::Vec<double, 5>(0.231222, -0.784899, -0.003257, -0.000105, 0.917205)));

  const Calibration fr3 = calibration_preset("fr3");
  EXPECT_EQ(fr3.camera_matrix(), cv::Matx33d(535.4, 0, 320.1, 0, 539.2, 247.6, 0, 0, 1));
  EXPECT_EQ(fr3.distortion(), (cv::Vec<double, 5>::all(0.0)));  // distributed undistorted

  for (const Calibration& preset : {fr1, fr2, fr3}) {
    EXPECT_EQ(preset.width, 640);
    EXPECT_EQ(preset.height, 480);
    EXPECT_EQ(preset.fps, 30.0);
  }
  EXPECT_EQ(calibration_preset_names().size(), 3u);
}

TEST(CalibrationPresets, UnknownNameListsTheKnownOnes) {
  const std::string message = message_of([] { calibration_preset("fr4"); });
  EXPECT_NE(message.find("unknown calibration preset 'fr4' (known: fr1, fr2, fr3)"), std::string::npos) << message;
}

TEST(CalibrationValidate, NamesTheContextAndField) {
  Calibration calibration = calibration_preset("fr1");
  calibration.fy = -1.0;
  EXPECT_EQ(message_of([&] { validate(calibration, "mine"); }), "mine: fy must be positive (got -1)");
  calibration = calibration_preset("fr1");
  calibration.k2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message_of([&] { validate(calibration, "mine"); }), "mine: k2 is not finite");
  calibration = calibration_preset("fr1");
  calibration.height = 0;
  EXPECT_EQ(message_of([&] { validate(calibration, "mine"); }), "mine: height must be positive (got 0)");
  EXPECT_NO_THROW(validate(calibration_preset("fr3"), "mine"));
}

using CalibrationYaml = SequenceFiles;

TEST_F(CalibrationYaml, RoundTripIsExact) {
  Calibration calibration = calibration_preset("fr2");
  calibration.k3 = 1e-7;  // a value whose text needs an exponent
  calibration.cx = 0.1;   // one that has no exact binary form
  calibration.fps = 20.0;
  const fs::path path = dir_ / "camera.yaml";
  write_calibration_yaml(path, calibration);
  EXPECT_EQ(read_calibration_yaml(path), calibration);
  std::ifstream in(path);
  std::string first_line;
  std::getline(in, first_line);
  EXPECT_EQ(first_line, "%YAML:1.0");  // what ORB-SLAM's files start with
}

TEST_F(CalibrationYaml, ReadsOrbSlamSettings) {
  // The shape of ORB-SLAM2's TUM1.yaml with width/height added, and k3 left out as in its EuRoC.yaml.
  const fs::path path = write_text("TUM1.yaml", R"(%YAML:1.0

#--------------------------------------------------------------------------------------------
# Camera Parameters. Adjust them!
#--------------------------------------------------------------------------------------------

# Camera calibration and distortion parameters (OpenCV)
Camera.fx: 517.306408
Camera.fy: 516.469215
Camera.cx: 318.643040
Camera.cy: 255.313989

Camera.k1: 0.262383
Camera.k2: -0.953104
Camera.p1: -0.005358
Camera.p2: 0.002628

Camera.width: 640
Camera.height: 480

# Camera frames per second
Camera.fps: 30.0

# Color order of the images (0: BGR, 1: RGB. It is ignored if images are grayscale)
Camera.RGB: 1

ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
)");
  Calibration expected = calibration_preset("fr1");
  expected.k3 = 0.0;
  EXPECT_EQ(read_calibration_yaml(path), expected);
}

TEST_F(CalibrationYaml, LoadCalibrationTakesPresetsAndFiles) {
  EXPECT_EQ(load_calibration("fr2"), calibration_preset("fr2"));
  const fs::path path = dir_ / "fr3.yaml";
  write_calibration_yaml(path, calibration_preset("fr3"));
  EXPECT_EQ(load_calibration(path.string()), calibration_preset("fr3"));
  EXPECT_NE(message_of([&] { load_calibration((dir_ / "nope.yaml").string()); }).find("calibration file not found"),
            std::string::npos);
}

TEST_F(CalibrationYaml, WriterRefusesAnInvalidCalibration) {
  Calibration calibration = calibration_preset("fr1");
  calibration.fx = 0.0;
  EXPECT_THROW(write_calibration_yaml(dir_ / "bad.yaml", calibration), std::invalid_argument);
}

struct BadYaml {
  const char* name;
  const char* replace;  // a line of the valid file ...
  const char* with;     // ... and what stands there instead
  const char* message;  // part of the expected message, after "FILE"
};

class CalibrationYamlErrors : public SequenceFiles, public ::testing::WithParamInterface<BadYaml> {};

TEST_P(CalibrationYamlErrors, NameFileAndKey) {
  const fs::path valid = dir_ / "valid.yaml";
  write_calibration_yaml(valid, calibration_preset("fr1"));
  std::ifstream in(valid);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const BadYaml& bad = GetParam();
  const std::size_t at = content.find(bad.replace);
  ASSERT_NE(at, std::string::npos) << bad.replace;
  content.replace(at, std::string(bad.replace).size(), bad.with);
  const fs::path path = write_text("bad.yaml", content);
  const std::string message = message_of([&] { read_calibration_yaml(path); });
  EXPECT_NE(message.find(path.string() + bad.message), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CalibrationYamlErrors,
    ::testing::Values(BadYaml{"MissingKey", "Camera.fy: 516.469215\n", "", ": missing key Camera.fy"},
                      BadYaml{"NotANumber", "Camera.cx: 318.64304", "Camera.cx: left",
                              ":6: Camera.cx: not a number: 'left' (Camera.cx)"},
                      BadYaml{"NaN", "Camera.cy: 255.313989", "Camera.cy: nan",
                              ":7: Camera.cy: non-finite value: 'nan' (Camera.cy)"},
                      BadYaml{"ZeroFocalLength", "Camera.fx: 517.306408", "Camera.fx: 0",
                              ":4: Camera.fx: must be positive (got 0)"},
                      BadYaml{"NegativeWidth", "Camera.width: 640", "Camera.width: -640",
                              ":13: Camera.width: must be positive (got -640)"},
                      BadYaml{"FractionalHeight", "Camera.height: 480", "Camera.height: 480.5",
                              ":14: Camera.height: not an integer (got 480.5)"},
                      BadYaml{"GivenTwice", "Camera.fps: 30.0", "Camera.fps: 30.0\nCamera.fps: 25.0",
                              ":16: Camera.fps given twice (also on line 15)"},
                      BadYaml{"MissingFps", "Camera.fps: 30.0\n", "", ": missing key Camera.fps"}),
    [](const auto& test_case) { return std::string(test_case.param.name); });

TEST_F(CalibrationYaml, MissingOrMalformedFileIsNamed) {
  const fs::path missing = dir_ / "missing.yaml";
  EXPECT_EQ(message_of([&] { read_calibration_yaml(missing); }), "calibration file not found: " + missing.string());
  EXPECT_EQ(message_of([&] { read_calibration_yaml(dir_); }),
            "calibration file " + dir_.string() + " is a directory, not a YAML file");
  const fs::path broken = write_text("broken.yaml", "%YAML:1.0\nCamera.fx: [1, 2\n");
  EXPECT_EQ(message_of([&] { read_calibration_yaml(broken); }),
            broken.string() + ":2: Camera.fx: list not closed with ']'");
  // A list at the top level made OpenCV's FileStorage assert, naming no file (found by the calibration fuzz
  // target); it holds no keys.
  const fs::path list = write_text("list.yaml", "%YAML:1.0\n- 517.3\n- 516.5\n");
  EXPECT_EQ(message_of([&] { read_calibration_yaml(list); }), list.string() + ": missing key Camera.fx");
}

// OpenCV's FileStorage, which read these files until 2026-12-23, looped for minutes on this 479-byte file
// (found by the calibration fuzz target; tests/fuzz/corpus/calibration_yaml/regression_filestorage_hang).
TEST_F(CalibrationYaml, AFileThatHungOpenCvsParserIsRefusedAtOnce) {
  const fs::path corpus =
      fs::path(KAZESLAM_SOURCE_DIR) / "tests/fuzz/corpus/calibration_yaml/regression_filestorage_hang";
  const std::string message = message_of([&] { read_calibration_yaml(corpus); });
  EXPECT_EQ(message, corpus.string() + ": missing key Camera.fx");
}

}  // namespace
}  // namespace kazeslam::io
