// Whole sequences: the TUM folder layout, poses read back, determinism, the built-in path and the room.
#include <algorithm>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <tbb/task_arena.h>

#include "kazeslam/io/sequence.hpp"
#include "kazeslam/render/camera.hpp"
#include "kazeslam/render/scene.hpp"
#include "kazeslam/render/sequence.hpp"
#include "render/render_fixtures.hpp"
#include "support/exception_message.hpp"
#include "support/test_data.hpp"

namespace kazeslam::render {
namespace {

namespace fs = std::filesystem;

// Small and quick: 96x72 frames with some blur and noise.
RenderOptions small_options(const fs::path& textures) {
  RenderOptions options;
  options.width = 96;
  options.height = 72;
  options.exposure_s = 0.01;
  options.noise_sigma = 2.0;
  options.seed = 5;
  options.textures_dir = textures;
  return options;
}

struct ListedFrame {
  double stamp;
  std::string file;
};

std::vector<ListedFrame> read_rgb_list(const fs::path& path) {
  std::ifstream in(path);
  std::vector<ListedFrame> frames;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    ListedFrame frame{};
    fields >> frame.stamp >> frame.file;
    frames.push_back(frame);
  }
  return frames;
}

std::vector<cv::Mat> read_frames(const fs::path& dir) {
  std::vector<cv::Mat> images;
  for (const ListedFrame& frame : read_rgb_list(dir / "rgb.txt")) {
    images.push_back(cv::imread((dir / frame.file).string(), cv::IMREAD_UNCHANGED));
  }
  return images;
}

bool identical(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  if (a.size() != b.size() || a.empty()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size() || cv::norm(a[i], b[i], cv::NORM_INF) != 0.0) return false;
  }
  return true;
}

using Sequence = test::TempDirTest;

TEST_F(Sequence, WritesTumLayoutWhosePosesReadBack) {
  const eval::Trajectory trajectory = procedural_trajectory(3.0, 2);
  // Real-looking stamps, some outside the trajectory (dropped), one between two ground-truth poses.
  const std::vector<double> requested = {-0.5, 0.0, 0.4123456, 1.0331, 2.99, 3.5};
  const RenderOptions options = small_options(make_texture_dir());
  const SequenceSummary summary = render_sequence(trajectory, requested, options, dir_ / "out");
  ASSERT_EQ(summary.frames, 4);

  const std::vector<ListedFrame> listed = read_rgb_list(dir_ / "out" / "rgb.txt");
  ASSERT_EQ(listed.size(), 4u);
  const eval::Trajectory ground_truth = eval::read_tum_trajectory(dir_ / "out" / "groundtruth.txt");
  for (const ListedFrame& frame : listed) {
    const cv::Mat image = cv::imread((dir_ / "out" / frame.file).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty()) << frame.file;
    EXPECT_EQ(image.type(), CV_8UC1);
    EXPECT_EQ(image.cols, 96);
    EXPECT_EQ(image.rows, 72);
    const auto match = std::find_if(ground_truth.begin(), ground_truth.end(),
                                    [&](const eval::StampedPose& p) { return std::abs(p.stamp - frame.stamp) < 1e-7; });
    ASSERT_NE(match, ground_truth.end()) << "no ground truth at frame stamp " << frame.stamp;
    const eval::StampedPose expected = *eval::interpolate(trajectory, frame.stamp);
    EXPECT_LT((match->position - expected.position).norm(), 1e-6) << frame.stamp;
    EXPECT_LT(match->orientation.angularDistance(expected.orientation), 1e-6) << frame.stamp;
  }
  EXPECT_NEAR(listed[1].stamp, 0.412346, 1e-9);  // stamps are rounded to the microsecond of the file name
  EXPECT_EQ(listed[1].file, "rgb/0.412346.png");
  // Between the first and the last frame the trajectory's own 100 Hz poses are there too.
  EXPECT_EQ(ground_truth.size(), 300u + 2u);  // own poses 0.00 ... 2.99 s, frames at 0.412346 and 1.0331 s

  // The io module opens the folder as a TUM sequence with the written calibration.
  const std::unique_ptr<io::Sequence> sequence = io::open_tum_sequence(dir_ / "out");
  EXPECT_EQ(sequence->size(), 4u);
  EXPECT_EQ(*sequence->calibration(), resized_calibration(options.calibration, 96, 72));
  EXPECT_EQ(sequence->load(0).size(), cv::Size(96, 72));
}

TEST_F(Sequence, PgmFramesHoldThePngFramesPixels) {
  const eval::Trajectory trajectory = procedural_trajectory(2.0, 3);
  RenderOptions options = small_options(make_texture_dir());
  options.max_frames = 2;
  render_sequence(trajectory, {}, options, dir_ / "png");
  options.frame_format = FrameFormat::Pgm;
  render_sequence(trajectory, {}, options, dir_ / "pgm");

  const std::vector<ListedFrame> listed = read_rgb_list(dir_ / "pgm" / "rgb.txt");
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[1].file, "rgb/0.033333.pgm");
  const std::vector<cv::Mat> pgm = read_frames(dir_ / "pgm");
  EXPECT_EQ(pgm[0].type(), CV_8UC1);
  EXPECT_TRUE(identical(pgm, read_frames(dir_ / "png")));
  // The io module reads it like any TUM folder.
  EXPECT_EQ(cv::norm(io::open_tum_sequence(dir_ / "pgm")->load(1), pgm[1], cv::NORM_INF), 0.0);

  EXPECT_EQ(parse_frame_format("pgm"), FrameFormat::Pgm);
  EXPECT_EQ(parse_frame_format("png"), FrameFormat::Png);
  EXPECT_THROW(parse_frame_format("jpg"), std::invalid_argument);
}

// A render into the folder of an earlier one leaves none of the earlier frames (they were left beside the
// new list), and files of the user's own stay; a sequence another tool wrote is refused untouched.
TEST_F(Sequence, ARenderReplacesAnEarlierOneAndRefusesForeignSequences) {
  const eval::Trajectory trajectory = procedural_trajectory(2.0, 3);
  RenderOptions options = small_options(make_texture_dir());
  options.max_frames = 3;
  const fs::path out = dir_ / "again";
  render_sequence(trajectory, {}, options, out);
  std::ofstream(out / "rgb" / "notes.txt") << "the user's own file";
  options.max_frames = 2;
  options.frame_format = FrameFormat::Pgm;
  render_sequence(trajectory, {}, options, out);
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(out / "rgb")) {
    files.push_back(entry.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"0.000000.pgm", "0.033333.pgm", "notes.txt"}));

  const fs::path foreign = dir_ / "foreign";
  fs::create_directories(foreign / "rgb");
  std::ofstream(foreign / "rgb.txt") << "# color images\n# timestamp filename\n0.0 rgb/0.0.png\n";
  std::ofstream(foreign / "rgb" / "0.0.png") << "a frame of a real dataset";
  const std::string message =
      kazeslam::test::message_of<std::runtime_error>([&] { render_sequence(trajectory, {}, options, foreign); });
  EXPECT_NE(message.find("holds a sequence that kazeslam render did not write"), std::string::npos) << message;
  EXPECT_TRUE(fs::exists(foreign / "rgb" / "0.0.png"));
  EXPECT_FALSE(fs::exists(foreign / "calibration.yaml"));
}

TEST_F(Sequence, ThirtyHertzWithoutStamps) {
  const std::vector<double> stamps = frame_stamps(procedural_trajectory(2.0, 1), {}, 30.0);
  ASSERT_EQ(stamps.size(), 61u);
  EXPECT_DOUBLE_EQ(stamps[1], 0.033333);
  EXPECT_DOUBLE_EQ(stamps.back(), 2.0);
}

TEST_F(Sequence, SameSeedSameImagesWhateverTheThreadCount) {
  const eval::Trajectory trajectory = procedural_trajectory(2.0, 3);
  RenderOptions options = small_options(make_texture_dir());
  options.max_frames = 3;
  render_sequence(trajectory, {}, options, dir_ / "a");
  tbb::task_arena one_thread(1);
  one_thread.execute([&] { render_sequence(trajectory, {}, options, dir_ / "one_thread"); });
  tbb::task_arena two_threads(2);
  two_threads.execute([&] { render_sequence(trajectory, {}, options, dir_ / "two_threads"); });
  options.seed = 6;
  render_sequence(trajectory, {}, options, dir_ / "other_seed");

  const std::vector<cv::Mat> a = read_frames(dir_ / "a");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_TRUE(identical(a, read_frames(dir_ / "one_thread")));
  EXPECT_TRUE(identical(a, read_frames(dir_ / "two_threads")));
  EXPECT_FALSE(identical(a, read_frames(dir_ / "other_seed")));
}

TEST_F(Sequence, RendersAlongTumFr1Xyz) {
  const fs::path ground_truth_file = kazeslam::test::shared_dir() / "data/tum/groundtruth/fr1_xyz.txt";
  const fs::path rgb_file = kazeslam::test::shared_dir() / "data/tum/rgb_timestamps/fr1_xyz.txt";
  if (!fs::exists(ground_truth_file) || !fs::exists(rgb_file)) {
    GTEST_SKIP() << "skipped: test data not found at " << ground_truth_file.string();
  }
  const eval::Trajectory trajectory = eval::read_tum_trajectory(ground_truth_file);
  io::SequenceOptions list_options;
  list_options.require_calibration = false;
  const std::vector<double> rgb_stamps = io::open_tum_sequence(rgb_file, list_options)->timestamps();
  const auto inside = std::count_if(rgb_stamps.begin(), rgb_stamps.end(), [&](double s) {
    return s >= trajectory.front().stamp && s <= trajectory.back().stamp;
  });
  EXPECT_EQ(frame_stamps(trajectory, rgb_stamps, 30.0).size(), static_cast<std::size_t>(inside));
  EXPECT_GT(inside, 700);

  RenderOptions options = small_options({});  // the opencv-doc photographs
  const std::vector<fs::path> photographs = default_texture_files(kazeslam::test::opencv_samples_dir());
  if (photographs.empty()) GTEST_SKIP() << "skipped: no opencv-doc photographs";
  options.max_frames = 4;
  options.calibration = io::calibration_preset("fr1");
  EXPECT_EQ(render_sequence(trajectory, rgb_stamps, options, dir_ / "fr1_xyz").frames, 4);
  EXPECT_EQ(read_frames(dir_ / "fr1_xyz").size(), 4u);
  // A textured room, not a blank one.
  cv::Scalar mean;
  cv::Scalar deviation;
  cv::meanStdDev(read_frames(dir_ / "fr1_xyz")[0], mean, deviation);
  EXPECT_GT(deviation[0], 10.0);
}

TEST_F(Sequence, ErrorsNameTheProblem) {
  const eval::Trajectory trajectory = procedural_trajectory(2.0, 1);
  try {
    frame_stamps(trajectory, {5.0, 6.0}, 30.0);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[0.000000, 2.000000]"), std::string::npos) << e.what();
  }
  std::ofstream(dir_ / "blocker") << "a file where the output folder should go";
  try {
    render_sequence(trajectory, {}, small_options(make_texture_dir()), dir_ / "blocker" / "out");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "blocker" / "out").string()), std::string::npos) << e.what();
  }
  RenderOptions negative = small_options({});
  negative.exposure_s = -1.0;
  EXPECT_THROW(render_sequence(trajectory, {}, negative, dir_ / "never"), std::invalid_argument);
  // Infinite values once rendered black frames (noise) or unblurred ones (exposure) without a word.
  RenderOptions infinite_exposure = small_options({});
  infinite_exposure.exposure_s = std::numeric_limits<double>::infinity();
  EXPECT_NE(kazeslam::test::message_of<std::invalid_argument>([&] {
              render_sequence(trajectory, {}, infinite_exposure, dir_ / "never");
            }).find("exposure must be zero or positive and finite, got inf"),
            std::string::npos);
  RenderOptions infinite_noise = small_options({});
  infinite_noise.noise_sigma = std::numeric_limits<double>::infinity();
  EXPECT_THROW(render_sequence(trajectory, {}, infinite_noise, dir_ / "never"), std::invalid_argument);
  EXPECT_NE(kazeslam::test::message_of<std::invalid_argument>([] { procedural_trajectory(1e12, 1); }).find("1 to 3600 s"),
            std::string::npos);
}

TEST(ProceduralTrajectory, HandHeldWithFastTurns) {
  const eval::Trajectory path = procedural_trajectory(20.0, 4);
  ASSERT_EQ(path.size(), 2001u);
  EXPECT_DOUBLE_EQ(path[1].stamp - path[0].stamp, 0.01);
  double fastest = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_LT((path[i].position - Eigen::Vector3d(0, 0, 1.5)).norm(), 1.2);
    // The image's down axis (camera y) stays close to the world's down.
    EXPECT_LT((path[i].orientation * Eigen::Vector3d::UnitY()).z(), -0.8);
    if (i > 0) fastest = std::max(fastest, path[i].orientation.angularDistance(path[i - 1].orientation) / 0.01);
  }
  const double degree = std::numbers::pi / 180.0;
  EXPECT_GT(fastest, 90.0 * degree);
  EXPECT_LT(fastest, 200.0 * degree);
  const eval::Trajectory again = procedural_trajectory(20.0, 4);
  EXPECT_EQ(again.back().position, path.back().position);
  EXPECT_NE(procedural_trajectory(20.0, 5).back().position, path.back().position);
}

TEST(RoomScene, ContainsThePathWithFurnitureClearOfIt) {
  const eval::Trajectory path = procedural_trajectory(20.0, 4);
  std::vector<Eigen::Vector3d> positions;
  for (const eval::StampedPose& pose : path) positions.push_back(pose.position);
  std::vector<Texture> textures;
  textures.push_back(test::constant_texture(100));
  textures.push_back(test::constant_texture(200));
  const RoomOptions options;
  const Scene scene = make_room_scene(positions, textures, 9, options);
  const Eigen::AlignedBox3d& room = scene.room().bounds;
  EXPECT_TRUE((room.sizes().array() >= options.minimum_size_m.array()).all());
  EXPECT_GE(scene.furniture().size(), 4u);
  for (const Eigen::Vector3d& p : positions) {
    EXPECT_GE((p - room.min()).minCoeff(), options.margin_m - 1e-9);
    EXPECT_GE((room.max() - p).minCoeff(), options.margin_m - 1e-9);
    for (const TexturedBox& box : scene.furniture())
      EXPECT_GE(box.bounds.exteriorDistance(p), options.camera_clearance_m);
  }
  for (const TexturedBox& box : scene.furniture()) EXPECT_DOUBLE_EQ(box.bounds.min().z(), room.min().z());
  const Scene same = make_room_scene(positions, textures, 9, options);
  ASSERT_EQ(same.furniture().size(), scene.furniture().size());
  EXPECT_TRUE(same.furniture()[0].bounds.isApprox(scene.furniture()[0].bounds));
  EXPECT_FALSE(
      make_room_scene(positions, textures, 10, options).furniture()[0].bounds.isApprox(scene.furniture()[0].bounds));
}

}  // namespace
}  // namespace kazeslam::render
