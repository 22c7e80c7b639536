// The stages of the tracking pipeline (pipeline.hpp draws them): the frame loader, the real-time arrival
// clock, the reader thread, the detection task, and the tracking loop that both schedules share.
#include "kazeslam/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

#include <tbb/task_group.h>

#include "kazeslam/pipeline/bounded_queue.hpp"

namespace kazeslam::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

struct LoadedFrame {
  std::size_t index = 0;
  double timestamp = 0.0;
  cv::Mat image;
  std::string error;
  Clock::time_point available;  // the start of its read; its arrival in real-time mode
  double read_ms = 0.0;
};

// When each frame reaches the tracker in real-time mode.
class ArrivalClock {
 public:
  ArrivalClock(const std::vector<double>& stamps, std::size_t frames, double playback_speed, Clock::time_point start)
      : stamps_(stamps), frames_(frames), speed_(playback_speed), start_(start) {}

  Clock::time_point arrival(std::size_t index) const {
    const double seconds = (stamps_[index] - stamps_.front()) / speed_;
    return start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
  // A newer frame has arrived: a camera would have overwritten this one.
  bool superseded(std::size_t index, Clock::time_point now) const {
    return index + 1 < frames_ && arrival(index + 1) <= now;
  }

 private:
  const std::vector<double>& stamps_;
  std::size_t frames_;
  double speed_;
  Clock::time_point start_;
};

// Frames in sequence order, decoded; in real-time mode frames already superseded are skipped undecoded.
class FrameLoader {
 public:
  FrameLoader(io::Sequence& sequence, std::size_t frames, const ArrivalClock* clock,
              std::atomic<std::size_t>& dropped, const std::atomic<bool>* stop)
      : sequence_(sequence), frames_(frames), clock_(clock), dropped_(dropped), stop_(stop) {}

  std::optional<LoadedFrame> next() {
    for (; next_index_ < frames_; ++next_index_) {
      if (stop_ && stop_->load()) return std::nullopt;
      const Clock::time_point now = Clock::now();
      if (clock_ && clock_->superseded(next_index_, now)) {
        ++dropped_;
        continue;
      }
      LoadedFrame frame;
      frame.index = next_index_++;
      frame.timestamp = sequence_.timestamp(frame.index);
      frame.available = now;
      io::FrameLoad load = sequence_.try_load(frame.index, io::ImageMode::Grey);
      frame.image = std::move(load.image);
      frame.error = std::move(load.error);
      frame.read_ms = ms_between(now, Clock::now());
      return frame;
    }
    return std::nullopt;
  }

 private:
  io::Sequence& sequence_;
  std::size_t frames_;
  const ArrivalClock* clock_;
  std::atomic<std::size_t>& dropped_;
  const std::atomic<bool>* stop_;
  std::size_t next_index_ = 0;
};

// The loader on its own thread, frames_in_flight ahead of the tracker. Closing the queue on destruction
// releases a reader blocked on a full queue, so that leaving the tracking loop for any reason joins it.
class ReaderThread {
 public:
  ReaderThread(FrameLoader& loader, std::size_t capacity)
      : queue_(capacity), thread_([this, &loader] { read_all(loader); }) {}
  ~ReaderThread() {
    queue_.close();
    thread_.join();
  }
  ReaderThread(const ReaderThread&) = delete;
  ReaderThread& operator=(const ReaderThread&) = delete;

  // nullopt at the end of the sequence; rethrows the reader's exception.
  std::optional<LoadedFrame> next() {
    std::optional<LoadedFrame> frame = queue_.pop();
    if (!frame && error_) std::rethrow_exception(error_);
    return frame;
  }

 private:
  void read_all(FrameLoader& loader) {
    try {
      while (std::optional<LoadedFrame> frame = loader.next()) {
        if (!queue_.push(std::move(*frame))) break;
      }
    } catch (...) {
      error_ = std::current_exception();  // published to the tracker by close()'s lock
    }
    queue_.close();
  }

  BoundedQueue<LoadedFrame> queue_;
  std::exception_ptr error_;
  std::thread thread_;
};

struct Detection {
  std::vector<cv::KeyPoint> keypoints;
  double ms = 0.0;
};

Detection detect_timed(slam::Detector& detector, const cv::Mat& image) {
  const Clock::time_point start = Clock::now();
  Detection detection{detector.detect(image), 0.0};
  detection.ms = ms_between(start, Clock::now());
  return detection;
}

// One detection at a time, as a TBB task beside the caller's filter. collect() joins it: while the
// caller waits it runs tasks of the detection's parallel loops (the detector runs them in the caller's
// arena when it uses every core), so that detection and filter share the cores without a thread more
// than there are cores, and the detection's loops never wait on a thread the filter has preempted.
class DetectionTask {
 public:
  explicit DetectionTask(slam::Detector& detector) : detector_(detector) {}
  // Leaving the tracking loop early (an exception) waits for a detection still running; its own error
  // is dropped then, since another one is on its way.
  ~DetectionTask() {
    try {
      tasks_.wait();
    } catch (...) {
    }
  }
  DetectionTask(const DetectionTask&) = delete;
  DetectionTask& operator=(const DetectionTask&) = delete;

  void submit(cv::Mat image) {
    tasks_.run([this, image = std::move(image)] { result_ = detect_timed(detector_, image); });
  }

  // Waits for the submitted detection, helping it; rethrows the detector's exception.
  Detection collect() {
    tasks_.wait();
    return *std::exchange(result_, std::nullopt);
  }

 private:
  slam::Detector& detector_;
  tbb::task_group tasks_;
  std::optional<Detection> result_;  // written by the task, read after wait()
};

// Real time: a camera system is set up before its first frame arrives. Detecting in the first frame
// before the clock starts makes the detector's plan and buffers and warms the decoder, which otherwise
// made the first frame the slowest of a run (AKAZE at 640x480: 26-33 ms of latency against at most 19-24
// for the rest, docs/performance.md). The tracker sees nothing of it, so the results do not change.
void prepare_detector(io::Sequence& sequence, slam::Detector& detector) {
  const io::FrameLoad first = sequence.try_load(0, io::ImageMode::Grey);
  if (!first.image.empty()) detector.detect(first.image);
}

}  // namespace

void PipelineOptions::validate() const {
  if (frames_in_flight < 1) throw std::invalid_argument("pipeline frames_in_flight must be at least 1");
  if (!(std::isfinite(playback_speed) && playback_speed > 0.0)) {
    throw std::invalid_argument("pipeline playback_speed must be finite and positive");
  }
}

PipelineSummary run_tracking(io::Sequence& sequence, slam::Detector& detector, slam::Tracker& tracker,
                             const PipelineOptions& options, const FrameCallback& on_frame,
                             const std::atomic<bool>* stop) {
  options.validate();
  const bool pipelined = options.schedule == Schedule::Pipelined;
  const std::size_t frames =
      options.max_frames > 0 ? std::min(options.max_frames, sequence.size()) : sequence.size();
  if (options.realtime && frames > 0) prepare_detector(sequence, detector);
  const Clock::time_point start = Clock::now();
  const std::optional<ArrivalClock> clock =
      options.realtime
          ? std::optional<ArrivalClock>(std::in_place, sequence.timestamps(), frames, options.playback_speed, start)
          : std::nullopt;
  std::atomic<std::size_t> dropped = 0;
  FrameLoader loader(sequence, frames, clock ? &*clock : nullptr, dropped, stop);
  std::optional<ReaderThread> reader;
  std::optional<DetectionTask> detection_task;
  if (pipelined) {
    reader.emplace(loader, options.frames_in_flight);
    detection_task.emplace(detector);
  }

  // The next frame the tracker takes: in real-time mode not before it arrives, and never once superseded.
  const auto next_frame = [&]() -> std::optional<LoadedFrame> {
    for (;;) {
      std::optional<LoadedFrame> frame = reader ? reader->next() : loader.next();
      if (!frame || !clock) return frame;
      std::this_thread::sleep_until(clock->arrival(frame->index));
      if (!clock->superseded(frame->index, Clock::now())) {
        frame->available = clock->arrival(frame->index);
        return frame;
      }
      ++dropped;
    }
  };

  const auto stop_requested = [stop] { return stop && stop->load(); };
  PipelineSummary summary;
  std::size_t last_index = 0;
  while (!stop_requested()) {
    std::optional<LoadedFrame> frame = next_frame();  // nullopt also when the loader saw the stop
    if (!frame) break;
    last_index = frame->index;

    TrackedFrame out;
    out.index = frame->index;
    out.timestamp = frame->timestamp;
    out.image = frame->image;
    out.load_error = std::move(frame->error);
    out.times.read = frame->read_ms;
    out.detected = !frame->image.empty() && tracker.wants_detections();
    if (out.detected && detection_task) detection_task->submit(frame->image);

    const Clock::time_point track_start = Clock::now();
    out.result = tracker.process(frame->image, frame->timestamp);
    const Clock::time_point track_end = Clock::now();
    out.times.track = ms_between(track_start, track_end);

    if (out.detected) {
      Detection detection = detection_task ? detection_task->collect() : detect_timed(detector, frame->image);
      if (detection_task) out.times.detect_wait = ms_between(track_end, Clock::now());
      out.detections = std::move(detection.keypoints);
      out.times.detect = detection.ms;
      tracker.add_detections(out.detections);
    }
    out.times.latency = ms_between(frame->available, Clock::now());
    out.observations = tracker.last_observations();
    ++summary.tracked;
    on_frame(out);
  }
  summary.interrupted = stop_requested();
  // Frames reached: all of them at the end of input; up to the last one taken when interrupted.
  summary.frames = summary.interrupted ? (summary.tracked > 0 ? last_index + 1 : 0) : frames;
  reader.reset();
  summary.dropped = dropped.load();
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace kazeslam::pipeline
