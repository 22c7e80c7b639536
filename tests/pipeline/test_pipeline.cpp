// The tracking pipeline against its sequential schedule on a rendered sequence: identical results for any
// schedule and thread count, errors from every stage surfacing, interruption, and real-time frame dropping.
#include "kazeslam/pipeline/pipeline.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <filesystem>
#include <stdexcept>
#include <thread>

#include "kazeslam/render/sequence.hpp"
#include "kazeslam/slam/camera.hpp"

namespace kazeslam::pipeline {
namespace {

namespace fs = std::filesystem;

// One second of the built-in hand-held path, 320x240 (to keep each test process short) with 10 ms of blur.
class PipelineTest : public ::testing::Test {
 public:
  struct Run {
    std::vector<TrackedFrame> frames;  // observations cleared: they point into the tracker
    PipelineSummary summary;
  };

 protected:
  static void SetUpTestSuite() {
    directory_ = fs::temp_directory_path() / ("kazeslam_pipeline_" + std::to_string(::getpid()));
    render::RenderOptions options;
    options.exposure_s = 0.01;
    options.width = 320;
    options.height = 240;
    render::render_sequence(render::procedural_trajectory(1.0, 3), {}, options, directory_);
  }
  static void TearDownTestSuite() { fs::remove_all(directory_); }

  static std::unique_ptr<io::Sequence> open() { return io::open_sequence(directory_); }

  static Run track(const PipelineOptions& options, int detector_threads, slam::Detector* detector = nullptr,
                   const std::function<void(const TrackedFrame&)>& also = {}, const std::atomic<bool>* stop = nullptr) {
    const std::unique_ptr<io::Sequence> sequence = open();
    slam::DetectorSettings settings;
    settings.threads = detector_threads;
    const std::unique_ptr<slam::Detector> akaze = slam::make_detector("akaze", settings);
    slam::Tracker tracker(*sequence->calibration());
    Run run;
    run.summary = run_tracking(*sequence, detector ? *detector : *akaze, tracker, options,
                               [&](const TrackedFrame& frame) {
                                 if (also) also(frame);
                                 run.frames.push_back(frame);
                                 run.frames.back().observations = {};
                               },
                               stop);
    return run;
  }

  static PipelineOptions with(Schedule schedule, std::size_t frames_in_flight = 4) {
    PipelineOptions options;
    options.schedule = schedule;
    options.frames_in_flight = frames_in_flight;
    return options;
  }

  static inline fs::path directory_;
};

void expect_identical(const PipelineTest::Run& a, const PipelineTest::Run& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const TrackedFrame& x = a.frames[i];
    const TrackedFrame& y = b.frames[i];
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.detected, y.detected);
    ASSERT_EQ(x.detections.size(), y.detections.size());
    for (std::size_t k = 0; k < x.detections.size(); ++k) {
      EXPECT_EQ(x.detections[k].pt, y.detections[k].pt);
      EXPECT_EQ(x.detections[k].response, y.detections[k].response);
    }
    EXPECT_EQ(x.result.position, y.result.position);  // bit for bit
    EXPECT_EQ(x.result.orientation.coeffs(), y.result.orientation.coeffs());
    EXPECT_EQ(x.result.stats.features, y.result.stats.features);
    EXPECT_EQ(x.result.stats.matched, y.result.stats.matched);
    EXPECT_EQ(x.result.stats.inliers(), y.result.stats.inliers());
    EXPECT_EQ(x.result.stats.added, y.result.stats.added);
  }
}

TEST_F(PipelineTest, TracksEveryFrameInOrderAndDetectsOnlyWhenTheMapNeedsFeatures) {
  const Run run = track(with(Schedule::Pipelined), 2);
  const std::size_t frames = open()->size();
  ASSERT_EQ(run.frames.size(), frames);
  EXPECT_EQ(run.summary.tracked, frames);
  EXPECT_EQ(run.summary.frames, frames);
  EXPECT_EQ(run.summary.dropped, 0u);
  EXPECT_FALSE(run.summary.interrupted);
  std::size_t detected = 0, tracked = 0;
  for (std::size_t i = 0; i < frames; ++i) {
    const TrackedFrame& frame = run.frames[i];
    EXPECT_EQ(frame.index, i);
    EXPECT_EQ(frame.detected, !frame.detections.empty() || frame.times.detect > 0.0);
    detected += frame.detected;
    tracked += !frame.result.stats.lost && !frame.result.stats.degraded;
    EXPECT_TRUE(frame.result.position.allFinite());
  }
  EXPECT_TRUE(run.frames.front().detected) << "the empty map wants features at once";
  EXPECT_GE(tracked, frames - 2) << "the first frame has no features to measure; the rest should track";
  EXPECT_GT(detected, 0u);
}

TEST_F(PipelineTest, PipelinedResultsAreBitIdenticalToSequentialWhateverTheThreads) {
  const Run sequential = track(with(Schedule::Sequential), 1);
  expect_identical(sequential, track(with(Schedule::Pipelined), 1));
  expect_identical(sequential, track(with(Schedule::Pipelined, 1), 2));
  expect_identical(sequential, track(with(Schedule::Sequential), 0));
  // The tracker's own parallel loops (the patch searches) and a detector with every core in the caller's
  // arena, in an arena of one thread: the detection then runs only when the tracker joins it.
  tbb::task_arena one_thread(1);
  one_thread.execute([&] { expect_identical(sequential, track(with(Schedule::Pipelined), 0)); });
}

// AKAZE that fails on its `failing_call`-th detection.
class FailingDetector : public slam::Detector {
 public:
  explicit FailingDetector(int failing_call) : failing_call_(failing_call) {}
  std::vector<cv::KeyPoint> detect(const cv::Mat& grey) override {
    if (++calls_ == failing_call_) throw std::runtime_error("detector failed on purpose");
    return akaze_->detect(grey);
  }
  std::string_view name() const override { return "failing"; }

 private:
  int failing_call_;
  int calls_ = 0;
  std::unique_ptr<slam::Detector> akaze_ = slam::make_detector("akaze");
};

TEST_F(PipelineTest, AnErrorInAnyStageStopsTheRunAndIsRethrown) {
  for (const Schedule schedule : {Schedule::Sequential, Schedule::Pipelined}) {
    FailingDetector detector(3);
    EXPECT_THROW(
        {
          try {
            track(with(schedule), 1, &detector);
          } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "detector failed on purpose");
            throw;
          }
        },
        std::runtime_error);
    std::size_t seen = 0;
    EXPECT_THROW(track(with(schedule), 1, nullptr,
                       [&](const TrackedFrame&) {
                         if (++seen == 4) throw std::logic_error("callback failed");
                       }),
                 std::logic_error);
    EXPECT_EQ(seen, 4u);
  }
}

TEST_F(PipelineTest, StopsAfterTheFrameInProgressWhenAskedTo) {
  for (const Schedule schedule : {Schedule::Sequential, Schedule::Pipelined}) {
    std::atomic<bool> stop = false;
    const Run run = track(with(schedule, 2), 1, nullptr,
                          [&](const TrackedFrame& frame) {
                            if (frame.index == 5) stop = true;
                          },
                          &stop);
    EXPECT_TRUE(run.summary.interrupted);
    EXPECT_EQ(run.summary.tracked, 6u);
    EXPECT_EQ(run.frames.size(), 6u);
    EXPECT_EQ(run.summary.frames, 6u);
  }
}

TEST_F(PipelineTest, RealTimeModeDropsTheFramesATooSlowTrackerMisses) {
  const double duration = open()->duration();
  for (const Schedule schedule : {Schedule::Sequential, Schedule::Pipelined}) {
    PipelineOptions options = with(schedule);
    options.realtime = true;
    // A callback of two frame periods: at most every second frame can be taken.
    const Run run = track(options, 1, nullptr, [](const TrackedFrame&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(67));
    });
    const std::size_t frames = open()->size();
    EXPECT_EQ(run.summary.tracked + run.summary.dropped, frames);
    EXPECT_GE(run.summary.dropped, frames / 3);
    EXPECT_EQ(run.frames.back().index, frames - 1) << "the last frame always arrives last and is taken";
    EXPECT_GE(run.summary.wall_seconds, duration) << "frames cannot be taken before they arrive";
    for (std::size_t i = 1; i < run.frames.size(); ++i) EXPECT_GT(run.frames[i].index, run.frames[i - 1].index);
  }
}

TEST_F(PipelineTest, RealTimeModeKeepsEveryFrameWhenTheTrackerKeepsUp) {
  PipelineOptions options = with(Schedule::Pipelined);
  options.realtime = true;
  options.playback_speed = 0.25;  // 7.5 frames per second: room for a loaded machine
  const Run run = track(options, 1);
  EXPECT_EQ(run.summary.dropped, 0u);
  EXPECT_EQ(run.summary.tracked, open()->size());
  // The detection that prepares the detector before the clock starts changes no result.
  expect_identical(track(with(Schedule::Sequential), 1), run);
}

TEST_F(PipelineTest, MaxFramesTracksOnlyTheFirstFrames) {
  for (const bool realtime : {false, true}) {
    PipelineOptions options = with(Schedule::Pipelined);
    options.max_frames = 7;
    options.realtime = realtime;
    const Run run = track(options, 1);
    EXPECT_EQ(run.summary.frames, 7u);
    EXPECT_EQ(run.summary.tracked + run.summary.dropped, 7u);
    EXPECT_EQ(run.frames.back().index, 6u) << "the last of the first 7 is never superseded by the 8th";
  }
}

TEST(PipelineOptions, RejectsInvalidValues) {
  PipelineOptions options;
  options.frames_in_flight = 0;
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options = {};
  options.playback_speed = 0.0;
  EXPECT_THROW(options.validate(), std::invalid_argument);
  options.playback_speed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(options.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace kazeslam::pipeline
