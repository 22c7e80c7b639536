// Reading, writing and interpolating TUM trajectories.
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "kazeslam/eval/trajectory.hpp"
#include "support/test_data.hpp"

namespace kazeslam::eval {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class TrajectoryFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("kazeslam_eval_") + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write_file(const std::string& name, const std::string& content) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << content;
    return path;
  }

  fs::path dir_;
};

// Runs the reader and returns its error message (empty when it succeeds).
std::string read_error(const fs::path& path) {
  try {
    read_tum_trajectory(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

TEST_F(TrajectoryFiles, ReadsPosesSkippingCommentsAndBlankLines) {
  const fs::path path = write_file("ok.txt",
                                   "# ground truth trajectory\n"
                                   "\n"
                                   "1.5 1 2 3 0 0 0 2\n"
                                   "   # indented comment\n"
                                   "\t2.25\t-1e-3 +4.5 6 0 0 1 1\r\n"
                                   "   \n");
  const Trajectory trajectory = read_tum_trajectory(path);
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_EQ(trajectory[0].stamp, 1.5);
  EXPECT_EQ(trajectory[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(trajectory[0].orientation.coeffs(), Eigen::Vector4d(0, 0, 0, 1));  // normalised from w = 2
  EXPECT_EQ(trajectory[1].stamp, 2.25);
  EXPECT_EQ(trajectory[1].position, Eigen::Vector3d(-1e-3, 4.5, 6));
  EXPECT_NEAR(trajectory[1].orientation.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-15);
}

// Found by tests/fuzz/fuzz_tum_trajectory.cpp: the plain norm of these overflowed, and the quaternions read
// as zero.
TEST_F(TrajectoryFiles, QuaternionsWithHugeComponentsNormaliseToTheirDirection) {
  const Trajectory trajectory =
      read_tum_trajectory(write_file("huge.txt", "1 0 0 0 1e200 0 0 0\n2 0 0 0 0 0 -1e300 1e300\n"));
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_EQ(trajectory[0].orientation.coeffs(), Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_NEAR(trajectory[1].orientation.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-15);
}

TEST_F(TrajectoryFiles, CommentOnlyFileGivesAnEmptyTrajectory) {
  EXPECT_TRUE(read_tum_trajectory(write_file("empty.txt", "# nothing\n\n")).empty());
}

struct BadLine {
  const char* name;
  const char* content;  // the bad line is always line 3
  const char* message;  // a part of the expected message
};

class ReaderErrors : public TrajectoryFiles, public ::testing::WithParamInterface<BadLine> {};

TEST_P(ReaderErrors, NameFileAndLine) {
  const BadLine& bad = GetParam();
  const fs::path path = write_file("bad.txt", std::string("# header\n1.0 0 0 0 0 0 0 1\n") + bad.content + "\n");
  const std::string message = read_error(path);
  EXPECT_NE(message.find(path.string() + ":3: "), std::string::npos) << message;
  EXPECT_NE(message.find(bad.message), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Trajectory, ReaderErrors,
    ::testing::Values(BadLine{"short", "2.0 0 0 0 0 0 1", "expected 8 values"},
                      BadLine{"long", "2.0 0 0 0 0 0 0 1 7", "found 9"},
                      BadLine{"word", "2.0 0 x 0 0 0 0 1", "not a number: 'x' (ty)"},
                      BadLine{"trailing_garbage", "2.0 0 0 0 0 0 0 1m", "not a number: '1m' (qw)"},
                      BadLine{"comma_separated", "2.0,0,0,0,0,0,0,1", "expected 8 values"},
                      BadLine{"nan", "2.0 nan 0 0 0 0 0 1", "non-finite value: 'nan' (tx)"},
                      BadLine{"inf", "inf 0 0 0 0 0 0 1", "non-finite value: 'inf' (timestamp)"},
                      BadLine{"overflow", "2.0 0 0 1e999 0 0 0 1", "out of range: '1e999' (tz)"},
                      BadLine{"zero_quaternion", "2.0 0 0 0 0 0 0 0", "zero-norm quaternion"},
                      BadLine{"duplicate_stamp", "1.0 0 0 0 0 0 0 1", "does not follow stamp 1 of line 2"},
                      BadLine{"going_back", "0.5 0 0 0 0 0 0 1", "strictly increasing"}),
    [](const ::testing::TestParamInfo<BadLine>& param_info) { return std::string(param_info.param.name); });

TEST_F(TrajectoryFiles, MissingFileIsNamed) {
  const fs::path path = dir_ / "absent.txt";
  EXPECT_EQ(read_error(path), "trajectory file not found: " + path.string());
}

TEST_F(TrajectoryFiles, WriteThenReadIsExactToThePrintedPrecision) {
  Trajectory trajectory;
  for (int k = 0; k < 50; ++k) {
    StampedPose pose;
    pose.stamp = 1305031098.6659 + k / 30.0;
    pose.position = Eigen::Vector3d(std::sin(k), 1e-4 * k - 2.0, 123.456789 * std::cos(3.0 * k));
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d(1, -2, 0.5).normalized()));
    trajectory.push_back(pose);
  }
  const fs::path path = dir_ / "written.txt";
  write_tum_trajectory(path, trajectory);
  const Trajectory read_back = read_tum_trajectory(path);
  ASSERT_EQ(read_back.size(), trajectory.size());
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    EXPECT_NEAR(read_back[k].stamp, trajectory[k].stamp, 0.5e-6 + 1e-7);  // 6 decimals, plus the double's ulp
    for (int axis = 0; axis < 3; ++axis) {
      const double value = trajectory[k].position(axis);
      EXPECT_NEAR(read_back[k].position(axis), value, 0.5e-8 * std::abs(value)) << k;  // 9 significant digits
    }
    EXPECT_LT(read_back[k].orientation.angularDistance(trajectory[k].orientation), 1e-8) << k;
  }
}

// Stamps less than a microsecond apart printed as one stamp, a file the reader refuses (found by
// tests/fuzz/fuzz_tum_trajectory.cpp): the writer refuses them first, and writes nothing.
TEST_F(TrajectoryFiles, WriterRefusesStampsThatWouldPrintAsOne) {
  Trajectory trajectory(3);
  trajectory[0].stamp = 1.0;
  trajectory[1].stamp = 1.0000001;
  trajectory[2].stamp = 1.0000002;
  const fs::path path = dir_ / "close.txt";
  try {
    write_tum_trajectory(path, trajectory);
    ADD_FAILURE() << "written";
  } catch (const std::invalid_argument& error) {
    const std::string expected = "poses 0 and 1 (stamps 1.000000 and 1.000000) are not a microsecond apart";
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(path));
  trajectory[1].stamp = 1.000001;
  trajectory[2].stamp = 1.000002;
  write_tum_trajectory(path, trajectory);
  EXPECT_EQ(read_tum_trajectory(path).size(), 3u);
}

TEST(Trajectory, RealGroundTruthSurvivesAWriteReadCycleExactly) {
  const fs::path path = test::shared_dir() / "data/tum/groundtruth/fr1_xyz.txt";
  const Trajectory ground_truth = fs::exists(path) ? read_tum_trajectory(path) : Trajectory{};
  KAZESLAM_SKIP_IF_MISSING(ground_truth, path);
  EXPECT_EQ(ground_truth.size(), 3000u);
  const fs::path copy = fs::temp_directory_path() / "kazeslam_eval_fr1_xyz_copy.txt";
  write_tum_trajectory(copy, ground_truth);
  const Trajectory read_back = read_tum_trajectory(copy);
  fs::remove(copy);
  ASSERT_EQ(read_back.size(), ground_truth.size());
  for (std::size_t k = 0; k < ground_truth.size(); ++k) {
    // The file's 4-decimal values print and parse back to the same doubles.
    EXPECT_EQ(read_back[k].stamp, ground_truth[k].stamp);
    EXPECT_EQ(read_back[k].position, ground_truth[k].position);
    EXPECT_LT(read_back[k].orientation.angularDistance(ground_truth[k].orientation), 1e-8);
  }
}

TEST(Trajectory, InterpolatesLinearlyAndBySlerpInsideItsRange) {
  Trajectory trajectory(3);
  trajectory[0].stamp = 1.0;
  trajectory[1] = {2.0, Eigen::Vector3d(2, 0, -4),
                   Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()))};
  trajectory[2] = {4.0, Eigen::Vector3d(2, 2, -4), trajectory[1].orientation};

  const auto quarter = interpolate(trajectory, 1.25);
  ASSERT_TRUE(quarter.has_value());
  EXPECT_EQ(quarter->stamp, 1.25);
  EXPECT_TRUE(quarter->position.isApprox(Eigen::Vector3d(0.5, 0, -1), 1e-15));
  EXPECT_NEAR(quarter->orientation.angularDistance(Eigen::Quaterniond::Identity()), std::numbers::pi / 8, 1e-15);
  EXPECT_NEAR(quarter->orientation.angularDistance(trajectory[1].orientation), 3 * std::numbers::pi / 8, 1e-15);

  const auto later = interpolate(trajectory, 3.0);
  ASSERT_TRUE(later.has_value());
  EXPECT_TRUE(later->position.isApprox(Eigen::Vector3d(2, 1, -4), 1e-15));

  for (double end : {1.0, 2.0, 4.0}) {
    const auto at_pose = interpolate(trajectory, end);
    ASSERT_TRUE(at_pose.has_value()) << end;
    EXPECT_EQ(at_pose->stamp, end);
  }
  EXPECT_EQ(interpolate(trajectory, 4.0)->position, Eigen::Vector3d(2, 2, -4));
  EXPECT_FALSE(interpolate(trajectory, 0.999).has_value());
  EXPECT_FALSE(interpolate(trajectory, 4.001).has_value());
  EXPECT_FALSE(interpolate(trajectory, std::nan("")).has_value());
  EXPECT_FALSE(interpolate(Trajectory{}, 1.0).has_value());
}

TEST(Trajectory, SlerpTakesTheShortWayForOppositeQuaternionSigns) {
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const Trajectory trajectory = {{0.0, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()},
                                 {1.0, Eigen::Vector3d::Zero(), Eigen::Quaterniond(-turn.coeffs())}};
  EXPECT_NEAR(interpolate(trajectory, 0.5)->orientation.angularDistance(Eigen::Quaterniond::Identity()), 0.1, 1e-15);
}

}  // namespace
}  // namespace kazeslam::eval
