// The tracking pipeline against its sequential schedule on the same rendered frames: the throughput it
// gains by reading and detecting beside the filter (docs/performance.md, "Timing regression tests").
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <memory>

#include "kazeslam/io/sequence.hpp"
#include "kazeslam/pipeline/pipeline.hpp"
#include "kazeslam/render/sequence.hpp"
#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/detector.hpp"
#include "perf/ratio_harness.hpp"

namespace kazeslam::pipeline {
namespace {

namespace fs = std::filesystem;

class RenderedSequence {
 public:
  // 40 sharp 640x480 frames of the built-in hand-held path.
  RenderedSequence() : directory_(fs::temp_directory_path() / ("kazeslam_perf_pipeline_" + std::to_string(::getpid()))) {
    render::RenderOptions options;
    options.exposure_s = 0.0;
    options.max_frames = 40;
    render::render_sequence(render::procedural_trajectory(2.0, 5), {}, options, directory_);
  }
  ~RenderedSequence() { fs::remove_all(directory_); }
  RenderedSequence(const RenderedSequence&) = delete;
  RenderedSequence& operator=(const RenderedSequence&) = delete;

  const fs::path& directory() const { return directory_; }

 private:
  fs::path directory_;
};

// One offline run over the whole sequence with a fresh tracker, as `kazeslam run` does.
void track(const fs::path& directory, Schedule schedule, slam::Detector& detector) {
  const std::unique_ptr<io::Sequence> sequence = io::open_sequence(directory);
  slam::Tracker tracker(*sequence->calibration());
  PipelineOptions options;
  options.schedule = schedule;
  run_tracking(*sequence, detector, tracker, options, [](const TrackedFrame&) {});
}

// The pipeline's purpose is to take work off the tracker's thread: reading and decoding go to the reader,
// detection to a TBB task beside the filter. So the ratio compares the CPU time of the thread that runs
// the tracker: all of the work in the sequential schedule; in the pipelined one the filter, the hand-offs
// and whatever part of the detection it takes on when it joins the task. A thread's CPU
// time does not count the time other jobs hold the cores, so the ratio holds on a busy machine, where a
// wall-time ratio of parallel work cannot (another job on the second core takes the overlap away: 0.98x
// and 1.07x measured). The wall-time throughput is in docs/results.md (`kazeslam run --pipeline on|off`).
// FAST keeps detection short, so that the ratio measures the overlap of reading with the filter, the
// pipeline's own part, rather than the detector's speed.
TEST(PipelineRatio, TrackerThreadWorkAgainstSequential) {
  const RenderedSequence frames;
  const std::unique_ptr<slam::Detector> detector = slam::make_detector("fast");
  // Measured on GenuineIntel AVX3 (2026-12-14, after the filter's matching and map-management speedups
  // shrank the pipelined side): 3.44-3.62x in 8 quiet runs, 3.73-3.77x in 4 beside a busy loop. Before
  // those speedups, 2.45-2.61x there but 2.08x in a CI run on the same machine type (the sequential side
  // 24% slower, the pipelined 52%: the reader and the tracker slowed each other; our guess: the host had
  // put the two vCPUs on one core), 15% below the smallest ratio there. A 30% slowdown (2.49-2.57x
  // measured, at most 3.77 / 1.3 = 2.90x) is therefore within that noise; the floor catches a 50% one
  // (2.22-2.31x measured, at most 2.51x) and leaves 21% below the smallest ratio for the CI machine. On
  // AuthenticAMD AVX2 (2026-12-17): 2.69-3.08x in 8 runs, 50% slower 1.92x (at most 2.05x); its floor
  // leaves 15% below and 12% above. Since the tracker's thread joins the detection task instead of
  // waiting for a worker thread (2026-12-17 evening), 2.24-2.59x in 11 runs there, 50% slower 1.45-1.65x
  // in 3 (at most 1.73x); the floor leaves 13% below and 13% above. No Intel machine was at hand
  // since: its floor is lowered by the same 16% the AMD ratios fell (2.70 -> 2.3x: 50% slower at most
  // 3.77 x 0.84 / 1.5 = 2.1x there), an estimate for that host. GenuineIntel AVX3 6/106 (2026-12-23, a
  // slower Intel host) measured 2.19-2.80x in 22 runs, 4 beside a busy loop, below that estimate in 2:
  // 50% slower at most 1.87x, so its floor leaves 9% below the smallest ratio and 7% above the slowed.
  // AuthenticAMD AVX3 25/17 (2026-12-24): 2.66-2.89x in 60 runs over an hour, 2.86-2.98x in 4 beside a
  // busy loop; 30% slower 2.03-2.18x in 10; then 2.58x, and 30% slower 1.79x, in a clean-clone CI run
  // with the host in a loaded state. A floor between 2.18x and 2.58x would leave under 9% on either
  // side, so the floor catches 50% (at most 2.98 / 1.5 = 1.99x): 15% below the smallest ratio, 10% above.
  test::expect_ratio_at_least_floor(
      {"sequential / pipelined work on the tracker's thread, 40 frames 640x480, FAST",
       {{"GenuineIntel AVX3 6/106", 2.0, 0.5},
        {"GenuineIntel AVX3", 2.3, 0.5},
        {"AuthenticAMD AVX2", 1.95, 0.5},
        {"AuthenticAMD AVX3 25/17", 2.2, 0.5}},
       9,
       test::TimeBase::CallerThreadCpu},
      [&] { track(frames.directory(), Schedule::Pipelined, *detector); },
      [&] { track(frames.directory(), Schedule::Sequential, *detector); });
}

}  // namespace
}  // namespace kazeslam::pipeline
