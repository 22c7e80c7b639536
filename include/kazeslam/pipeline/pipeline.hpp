// The tracking pipeline: EKF MonoSLAM over a sequence with reading, detection and filtering overlapped.
//
// Pipelined schedule, frame k (the stages and what joins them):
//
//   reader thread               tracker (the caller's thread)                  detection task (TBB)
//   load + decode k+1, k+2 ..   pop k
//        |                        wants_detections()? ── yes: submit image k ──> detect(k)
//        +-> BoundedQueue ──>     process(k): map management from k-1's           |
//            (frames_in_flight)     detections, predict, match, RANSAC, update      |
//                                 join detect(k) <────────────────────────────────+
//                                 add_detections(k), on_frame(k)
//
// Joining, the tracker's thread runs the detection's remaining parallel work itself (a TBB task_group
// wait), so that the cores the filter leaves go to the detection and no thread waits idle for another.
// Detection of frame k runs beside the filter on frame k because its keypoints are needed only at frame
// k+1, where map management chooses which to initialise from the filter's predictions; whether frame k is
// detected at all is decided before it is tracked (slam::MapOptions::detection_margin). The sequential
// schedule runs the same steps one after another on the caller's thread, so both give bit-identical
// results whatever the thread counts.
//
// Real-time mode: the detector is first run once on frame 0, as a camera system is set up before it
// streams; then frame k arrives at its timestamp's offset from the first (divided by playback_speed),
// decoded, as from a camera; a frame is dropped when a newer one has arrived before the tracker could take
// it. Offline mode tracks every frame as fast as it can.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "kazeslam/io/sequence.hpp"
#include "kazeslam/slam/detector.hpp"
#include "kazeslam/slam/tracker.hpp"

namespace kazeslam::pipeline {

enum class Schedule { Sequential, Pipelined };

struct PipelineOptions {
  Schedule schedule = Schedule::Pipelined;
  std::size_t frames_in_flight = 4;  // decoded frames the reader may hold ahead of the tracker
  bool realtime = false;
  double playback_speed = 1.0;       // real-time mode: 2 delivers frames twice as fast as recorded
  std::size_t max_frames = 0;        // track at most the sequence's first max_frames frames; 0: all

  void validate() const;  // throws std::invalid_argument naming the option
};

// Milliseconds.
struct FrameTimes {
  double read = 0.0;         // load and decode
  double detect = 0.0;       // 0 when the frame was not detected
  double track = 0.0;        // slam::Tracker::process()
  double detect_wait = 0.0;  // the tracker idle after process(), waiting for the frame's detection
  // From the frame's arrival (real-time) or the start of its read (offline) to its pose.
  double latency = 0.0;
};

struct TrackedFrame {
  std::size_t index = 0;  // in the sequence
  double timestamp = 0.0;
  cv::Mat image;          // grey, as loaded; empty when it could not be (load_error says why)
  std::string load_error;
  bool detected = false;
  std::vector<cv::KeyPoint> detections;
  slam::FrameResult result;
  std::span<const slam::FeatureObservation> observations;  // the tracker's, valid during the callback
  FrameTimes times;
};

struct PipelineSummary {
  std::size_t frames = 0;   // of the sequence that were reached (all, or max_frames, unless interrupted)
  std::size_t tracked = 0;  // given to the tracker
  std::size_t dropped = 0;  // real-time mode: superseded before the tracker took them
  double wall_seconds = 0.0;
  bool interrupted = false;

  double frames_per_second() const { return wall_seconds > 0.0 ? static_cast<double>(tracked) / wall_seconds : 0.0; }
};

using FrameCallback = std::function<void(const TrackedFrame&)>;

// Tracks `sequence` with `tracker`, detecting new features with `detector`. `on_frame` runs on the caller's
// thread once per tracked frame, in sequence order, before the next frame is tracked; a slow callback slows
// the pipeline. An exception from any stage (reader, detector, tracker, callback) stops every stage and is
// rethrown here. When `stop` becomes true (a SIGINT handler, say) the run ends after the frame in progress,
// with `interrupted` set. Throws std::invalid_argument for invalid options.
PipelineSummary run_tracking(io::Sequence& sequence, slam::Detector& detector, slam::Tracker& tracker,
                             const PipelineOptions& options, const FrameCallback& on_frame,
                             const std::atomic<bool>* stop = nullptr);

}  // namespace kazeslam::pipeline
