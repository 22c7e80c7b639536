// kazeslam run: EKF MonoSLAM on an image sequence through the tracking pipeline - the TUM trajectory,
// per-frame statistics, the time per stage and, when the sequence has ground truth, the trajectory error.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "kazeslam/eval/ate.hpp"
#include "kazeslam/io/sequence.hpp"
#include "kazeslam/pipeline/pipeline.hpp"
#include "kazeslam/scalespace/detector.hpp"
#include "kazeslam/slam/detector.hpp"
#include "kazeslam/slam/tracker.hpp"
#include "kazeslam/viz/frame_selection.hpp"
#include "kazeslam/viz/overlay.hpp"
#include "options_cli.hpp"
#include "progress_bar.hpp"
#include "run_sequence.hpp"
#include "timing.hpp"
#include "trajectory_plot.hpp"

namespace kazeslam::cli {

namespace {

struct FrameRecord {
  std::size_t index = 0;
  slam::FrameStats stats;
  bool detected = false;
  std::size_t detections = 0;
  pipeline::FrameTimes times;
};

void write_stats_csv(const std::string& path, const std::vector<FrameRecord>& frames) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "frame,timestamp,dt_ticks,features,inverse_depth,xyz,state_dimension,detected,detections,predicted,searched,"
         "matched,low_innovation_inliers,rescued,added,deleted,converted,hypotheses,read_ms,detect_ms,detect_wait_ms,"
         "map_ms,prediction_ms,measurement_ms,matching_ms,ransac_ms,low_update_ms,rescue_ms,high_update_ms,filter_ms,"
         "latency_ms,degraded,lost,issues\n"
      << std::setprecision(17);
  for (const FrameRecord& f : frames) {
    const slam::FrameStats& s = f.stats;
    const slam::StageTimes& t = s.times;
    out << f.index << ',' << s.timestamp << ',' << std::setprecision(6) << s.dt_ticks << ',' << s.features << ','
        << s.inverse_depth_features << ',' << s.xyz_features << ',' << s.state_dimension << ',' << f.detected << ','
        << f.detections << ',' << s.predicted << ',' << s.searched << ',' << s.matched << ',' << s.low_innovation_inliers
        << ',' << s.rescued << ',' << s.added << ',' << s.deleted << ',' << s.converted << ',' << s.hypotheses << ','
        << f.times.read << ',' << f.times.detect << ',' << f.times.detect_wait << ',' << t.map_management << ','
        << t.prediction << ',' << t.measurement_prediction << ',' << t.matching << ',' << t.ransac << ','
        << t.low_innovation_update << ',' << t.rescue << ',' << t.high_innovation_update << ',' << t.total << ','
        << f.times.latency << ',' << s.degraded << ',' << s.lost << ',' << s.issues.to_string() << '\n'
        << std::setprecision(17);
  }
  if (!out) throw std::runtime_error("error while writing " + path);
}

std::string number_or_null(const std::optional<double>& value) {
  if (!value) return "null";
  std::ostringstream out;
  out << std::setprecision(10) << *value;
  return out.str();
}

// Mean milliseconds per tracked frame of each stage, the combined-runtime table of docs/results.md.
struct StageMeans {
  double read = 0, detect = 0, map_management = 0, prediction = 0, matching = 0, ransac = 0, update = 0, filter = 0;
  double detect_wait = 0;
  std::size_t detected_frames = 0;
};

StageMeans stage_means(const std::vector<FrameRecord>& frames) {
  StageMeans m;
  for (const FrameRecord& f : frames) {
    const slam::StageTimes& t = f.stats.times;
    m.read += f.times.read;
    m.detect += f.times.detect;
    m.detect_wait += f.times.detect_wait;
    m.map_management += t.map_management;
    m.prediction += t.prediction;
    m.matching += t.measurement_prediction + t.matching;
    m.ransac += t.ransac;
    m.update += t.low_innovation_update + t.rescue + t.high_innovation_update;
    m.filter += t.total;
    m.detected_frames += f.detected;
  }
  const double n = std::max<double>(1.0, static_cast<double>(frames.size()));
  for (double* v : {&m.read, &m.detect, &m.detect_wait, &m.map_management, &m.prediction, &m.matching, &m.ransac,
                    &m.update, &m.filter}) {
    *v /= n;
  }
  return m;
}

std::string stage_means_json(const StageMeans& m) {
  std::ostringstream out;
  out << std::setprecision(6) << "{\"read\":" << m.read << ",\"detect\":" << m.detect
      << ",\"map_management\":" << m.map_management << ",\"prediction\":" << m.prediction
      << ",\"matching\":" << m.matching << ",\"ransac\":" << m.ransac << ",\"update\":" << m.update
      << ",\"filter\":" << m.filter << ",\"detect_wait\":" << m.detect_wait << "}";
  return out.str();
}

std::atomic<bool> g_interrupted = false;

extern "C" void request_stop(int) { g_interrupted.store(true); }

// Ctrl-C ends the run after the frame in progress, so that what was tracked is still written out.
class InterruptScope {
 public:
  InterruptScope() : previous_(std::signal(SIGINT, request_stop)) { g_interrupted.store(false); }
  ~InterruptScope() { std::signal(SIGINT, previous_); }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  void (*previous_)(int);
};

// A calibration for another image size than the sequence's frames would leave every frame untracked
// ("bad_image"): refused up front, naming both sizes and where the calibration came from.
void check_calibration_fits(io::Sequence& sequence, const std::string& path) {
  const io::Calibration& calibration = *sequence.calibration();
  const io::FrameLoad first = sequence.try_load(0, io::ImageMode::Grey);
  if (first.image.empty()) return;  // reported as the frame is tracked
  if (first.image.cols == calibration.width && first.image.rows == calibration.height) return;
  throw std::runtime_error("sequence " + path + ": frame 0 (" + sequence.frame_description(0) + ") is " +
                           std::to_string(first.image.cols) + "x" + std::to_string(first.image.rows) +
                           " but the calibration (" + sequence.calibration_source() + ") is for " +
                           std::to_string(calibration.width) + "x" + std::to_string(calibration.height) +
                           " images (--calib or --preset give another)");
}

// The tracker of the sequence's camera. The camera model's own checks (finite intrinsics, a distortion
// that inverts inside the image) get the calibration's origin in their message; the options are checked
// first, so that their errors are not taken for the calibration's.
std::unique_ptr<slam::Tracker> make_tracker(const io::Sequence& sequence, const slam::TrackerOptions& options) {
  options.validate();
  try {
    return std::make_unique<slam::Tracker>(*sequence.calibration(), options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("calibration (" + sequence.calibration_source() + "): " + e.what());
  }
}

// Real-time playback waits for each frame's stamp, however far ahead it lies: a gap of hours in the
// stamps, or a tiny --speed, would look like a hang.
constexpr double kLongWaitSeconds = 10.0;

void warn_of_long_waits(const io::Sequence& sequence, const pipeline::PipelineOptions& options) {
  const std::vector<double>& stamps = sequence.timestamps();
  const std::size_t frames = options.max_frames > 0 ? std::min(options.max_frames, stamps.size()) : stamps.size();
  for (std::size_t i = 1; i < frames; ++i) {
    const double wait = (stamps[i] - stamps[i - 1]) / options.playback_speed;
    if (wait > kLongWaitSeconds) {
      std::cerr << "kazeslam: real time: frame " << i << " arrives " << wait << " s after frame " << i - 1
                << "; the playback waits for it (--speed plays faster)\n";
      return;
    }
  }
}

// Frames that could not be read, or not tracked for their size, are named on stderr (the first
// kMaxBadFrameWarnings of them; --stats lists every frame's issues).
constexpr std::size_t kMaxBadFrameWarnings = 10;

void warn_of_bad_frame(const io::Sequence& sequence, const pipeline::TrackedFrame& frame,
                       const io::Calibration& calibration, std::size_t& bad_frames) {
  std::string problem;
  if (!frame.load_error.empty()) {
    problem = frame.load_error;
  } else if (frame.result.stats.issues.bad_image) {
    problem = sequence.frame_description(frame.index) + " is " + std::to_string(frame.image.cols) + "x" +
              std::to_string(frame.image.rows) + ", not the calibration's " + std::to_string(calibration.width) +
              "x" + std::to_string(calibration.height);
  } else {
    return;
  }
  if (++bad_frames <= kMaxBadFrameWarnings) {
    std::cerr << "kazeslam: frame " << frame.index << " not tracked: " << problem << '\n';
  } else if (bad_frames == kMaxBadFrameWarnings + 1) {
    std::cerr << "kazeslam: more frames not tracked (the --stats file lists every frame's issues)\n";
  }
}

}  // namespace

void run_sequence(const RunArgs& args) {
  // The arguments first, the files after.
  slam::DetectorSettings detector_settings;
  detector_settings.akaze_backend = scalespace::parse_backend(args.backend);
  detector_settings.threads = args.threads;
  const std::unique_ptr<slam::Detector> detector = slam::make_detector(args.detector, detector_settings);
  pipeline::PipelineOptions pipeline_options;
  pipeline_options.schedule = args.pipelined ? pipeline::Schedule::Pipelined : pipeline::Schedule::Sequential;
  pipeline_options.realtime = args.realtime;
  pipeline_options.playback_speed = args.playback_speed;
  if (args.frames_in_flight < 1) throw std::invalid_argument("--frames-in-flight must be at least 1");
  pipeline_options.frames_in_flight = static_cast<std::size_t>(args.frames_in_flight);
  if (args.max_frames < 0) throw std::invalid_argument("--max-frames must not be negative");
  pipeline_options.max_frames = static_cast<std::size_t>(args.max_frames);
  pipeline_options.validate();

  io::SequenceOptions sequence_options;
  if (!args.calibration_yaml.empty()) {
    sequence_options.calibration = io::read_calibration_yaml(args.calibration_yaml);
    sequence_options.calibration_source = args.calibration_yaml;
  }
  if (!args.preset.empty()) {
    sequence_options.calibration = io::calibration_preset(args.preset);
    sequence_options.calibration_source = "--preset " + args.preset;
  }
  const std::unique_ptr<io::Sequence> sequence = io::open_sequence(args.sequence, sequence_options);
  if (sequence->size() == 0) throw std::runtime_error("sequence " + args.sequence + " holds no frames");
  if (!args.plot_png.empty() && !sequence->ground_truth()) {
    throw std::runtime_error("--plot needs ground truth, and sequence " + args.sequence + " has none");
  }
  const io::Calibration& calibration = *sequence->calibration();
  check_calibration_fits(*sequence, args.sequence);

  slam::TrackerOptions options;
  // One tick is one frame of the camera's nominal rate, as in the reference (its noise values are per frame).
  if (calibration.fps > 0.0) options.tick_seconds = 1.0 / calibration.fps;
  options.map.detection_margin = args.detection_margin;
  options.map.initialisation_surplus = args.initialisation_surplus;
  options.map.max_feature_age = args.max_feature_age;
  options.ransac.seed = args.seed;
  options.ransac.inlier_threshold_px = args.ransac_threshold_px;
  const std::unique_ptr<slam::Tracker> tracker = make_tracker(*sequence, options);
  if (args.realtime) warn_of_long_waits(*sequence, pipeline_options);

  const viz::FrameSelection overlay_frames =
      args.viz_frames.empty() ? viz::FrameSelection() : viz::FrameSelection::parse(args.viz_frames);
  std::optional<viz::OverlaySink> overlays;
  if (!args.viz_dir.empty() || !args.viz_video.empty() || args.viz_window) {
    viz::OverlaySinkOptions sink_options;
    sink_options.directory = args.viz_dir;
    sink_options.video = args.viz_video;
    if (sequence->rate() > 0.0) sink_options.video_fps = sequence->rate();
    sink_options.window = args.viz_window;
    overlays.emplace(sink_options);
    if (args.viz_window && !overlays->shows_window()) std::cerr << "kazeslam: no display (DISPLAY is unset): no window\n";
  }

  eval::Trajectory trajectory;
  std::size_t bad_frames = 0;
  std::vector<FrameRecord> frames;
  frames.reserve(sequence->size());
  std::optional<ProgressBar> progress;
  if (args.progress && !args.json) {
    progress.emplace(pipeline_options.max_frames > 0 ? std::min(pipeline_options.max_frames, sequence->size())
                                                     : sequence->size());
  }
  const InterruptScope interrupt_scope;
  const pipeline::PipelineSummary summary = pipeline::run_tracking(
      *sequence, *detector, *tracker, pipeline_options,
      [&](const pipeline::TrackedFrame& frame) {
        frames.push_back({frame.index, frame.result.stats, frame.detected, frame.detections.size(), frame.times});
        trajectory.push_back({frame.timestamp, frame.result.position, frame.result.orientation});
        if (overlays && overlay_frames.contains(frame.index) && !frame.image.empty()) {
          overlays->write(frame.index, viz::draw_tracking_overlay(frame.image, frame.detections, frame.observations,
                                                                  frame.result.stats));
        }
        warn_of_bad_frame(*sequence, frame, calibration, bad_frames);
        if (progress) progress->update(frame.index + 1, frame.index + 1 - frames.size());
      },
      &g_interrupted);
  progress.reset();

  if (!args.trajectory_out.empty()) eval::write_tum_trajectory(args.trajectory_out, trajectory);
  if (!args.stats_csv.empty()) write_stats_csv(args.stats_csv, frames);

  std::size_t lost = 0, degraded = 0;
  std::vector<double> latencies;
  for (const FrameRecord& f : frames) {
    lost += f.stats.lost;
    degraded += f.stats.degraded;
    latencies.push_back(f.times.latency);
  }
  const std::size_t tracked = frames.size() - lost - degraded;
  const double fps = summary.frames_per_second();
  const Summary latency = summarise(latencies);
  const StageMeans means = stage_means(frames);
  std::optional<eval::Evaluation> evaluation;
  std::string evaluation_error;
  if (const eval::Trajectory* truth = sequence->ground_truth()) {
    try {
      evaluation = eval::evaluate(*truth, trajectory);
    } catch (const std::invalid_argument& e) {
      evaluation_error = e.what();
    }
  }
  if (evaluation && !args.plot_png.empty()) {
    plot_trajectory_errors(args.plot_png, *sequence->ground_truth(), trajectory, *evaluation);
  }
  const std::optional<double> ate_se3 = evaluation ? std::optional(evaluation->se3.statistics.rmse) : std::nullopt;
  const std::optional<double> ate_sim3 = evaluation ? std::optional(evaluation->sim3.statistics.rmse) : std::nullopt;
  const char* schedule = args.pipelined ? "pipelined" : "sequential";

  if (args.json) {
    std::cout << "{\"sequence\":\"" << json_escape(sequence->name()) << "\",\"detector\":\"" << args.detector
              << "\",\"schedule\":\"" << schedule << "\",\"realtime\":" << std::boolalpha << args.realtime
              << ",\"interrupted\":" << summary.interrupted << std::noboolalpha << ",\"frames\":" << frames.size()
              << ",\"tracked_frames\":" << tracked << ",\"degraded_frames\":" << degraded << ",\"lost_frames\":" << lost
              << ",\"dropped_frames\":" << summary.dropped << ",\"detected_frames\":" << means.detected_frames
              << ",\"fps\":" << std::setprecision(6) << fps << ",\"wall_s\":" << summary.wall_seconds
              << ",\"latency_ms\":{\"median\":" << latency.median << ",\"max\":" << latency.max
              << "},\"stage_ms\":" << stage_means_json(means) << ",\"ate_se3_rmse\":" << number_or_null(ate_se3)
              << ",\"ate_sim3_rmse\":" << number_or_null(ate_sim3) << ",\"sim3_scale\":"
              << number_or_null(evaluation ? std::optional(evaluation->sim3.statistics.scale) : std::nullopt)
              << ",\"associated_poses\":" << (evaluation ? evaluation->pairs.size() : 0) << "}\n";
    return;
  }
  std::cout << "sequence:  " << sequence->name() << " (" << sequence->size() << " frames, calibration "
            << sequence->calibration_source() << ")\n"
            << "detector:  " << args.detector << ", " << schedule << (args.realtime ? ", real time" : ", offline") << "\n";
  if (summary.interrupted) std::cout << "interrupted after " << frames.size() << " frames\n";
  std::cout << "frames:    " << tracked << " tracked, " << degraded << " degraded, " << lost << " lost";
  if (args.realtime) std::cout << ", " << summary.dropped << " dropped";
  std::cout << "\n"
            << std::fixed << std::setprecision(1) << "speed:     " << fps << " frames/s, latency median "
            << latency.median << " ms, max " << latency.max << " ms\n"
            << std::setprecision(2) << "stages:    ms per frame: read " << means.read << ", detect " << means.detect
            << " (" << means.detected_frames << " frames detected), filter " << means.filter << " (map "
            << means.map_management << ", predict " << means.prediction << ", match " << means.matching << ", ransac "
            << means.ransac << ", update " << means.update << ")\n";
  if (evaluation) {
    std::cout << std::setprecision(4) << "ATE rmse:  " << *ate_se3 << " m after SE(3) alignment, " << *ate_sim3
              << " m after Sim(3) (scale " << evaluation->sim3.statistics.scale << ", " << evaluation->pairs.size()
              << " poses)\n";
  } else {
    std::cout << "ATE:       " << (evaluation_error.empty() ? "no ground truth" : "not computed: " + evaluation_error) << "\n";
  }
  if (!args.trajectory_out.empty()) std::cout << "trajectory written to " << args.trajectory_out << "\n";
  if (!args.stats_csv.empty()) std::cout << "statistics written to " << args.stats_csv << "\n";
  if (evaluation && !args.plot_png.empty()) std::cout << "trajectory plot written to " << args.plot_png << "\n";
  if (!args.viz_dir.empty()) std::cout << "overlays written to " << args.viz_dir << "\n";
  if (!args.viz_video.empty()) std::cout << "overlay video written to " << args.viz_video << "\n";
}

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "EKF MonoSLAM (inverse depth, active search, 1-point RANSAC) on an image "
                                            "sequence; ATE when it has ground truth");
  cmd->add_option("--sequence", args->sequence, "TUM RGB-D or EuRoC folder, folder of images, or video file")->required();
  CLI::Option* calib = cmd->add_option("--calib", args->calibration_yaml, "Calibration YAML in ORB-SLAM's layout");
  cmd->add_option("--preset", args->preset, "Calibration preset: fr1, fr2, fr3")->excludes(calib);
  cmd->add_option("--detector", args->detector, "Detector of new features: akaze, fast, orb, harris")->capture_default_str();
  cmd->add_option("--backend", args->backend, "AKAZE backend: reference, cpu, opencl or auto")->capture_default_str();
  cmd->add_option("--threads", args->threads, "AKAZE threads (0: every core)")
      ->check(CLI::Range(0, scalespace::Detector::kMaxThreads))
      ->capture_default_str();
  cmd->add_option("--out", args->trajectory_out, "Write the estimated trajectory (TUM format)");
  cmd->add_option("--stats", args->stats_csv, "Write per-frame statistics (CSV)");
  cmd->add_option("--plot", args->plot_png, "Write the top view and error plot (needs ground truth)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_option_function<std::string>(
         "--pipeline",
         [args](const std::string& value) { args->pipelined = value == "on"; },
         "on: read and detect beside the filter; off: one stage after another (same results)")
      ->check(CLI::IsMember({"on", "off"}))
      ->default_str("on");
  cmd->add_flag("--realtime", args->realtime, "Deliver frames at the sequence's rate and drop those the tracker misses");
  cmd->add_option("--speed", args->playback_speed, "Real-time playback speed (2: twice as fast)")->capture_default_str();
  cmd->add_option("--frames-in-flight", args->frames_in_flight, "Frames read ahead of the tracker")->capture_default_str();
  cmd->add_option("--detection-margin", args->detection_margin,
                  "Detect a frame only when the one before measured fewer than 25 + this many features "
                  "(large: every frame)")
      ->capture_default_str();
  cmd->add_option("--init-surplus", args->initialisation_surplus,
                  "Initialise features up to 25 + this many measured, so that one detection serves several frames")
      ->capture_default_str();
  cmd->add_option("--max-frames", args->max_frames, "Track only the first N frames (0: all)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of 1-point RANSAC's hypotheses")
      ->check(seed_range())
      ->capture_default_str();
  cmd->add_option("--ransac-threshold", args->ransac_threshold_px,
                  "1-point RANSAC: reprojection distance of a low-innovation inlier, pixels")
      ->capture_default_str();
  cmd->add_option("--max-feature-age", args->max_feature_age,
                  "The paper's pruning: delete features older than this many EKF cycles (0: never)")
      ->capture_default_str();
  cmd->add_option("--viz", args->viz_dir, "Write an overlay per frame (detections, search ellipses, RANSAC "
                                           "inliers and rejections) as DIR/frame_NNNNNN.png");
  cmd->add_option("--viz-video", args->viz_video, "Also write the overlays as a video (MJPG, e.g. run.avi)");
  cmd->add_flag("--viz-window", args->viz_window, "Show the overlays live when a display is present");
  cmd->add_option("--viz-frames", args->viz_frames,
                  "Overlays of these frames only: N, A-B, A- and A-B/S or A-/S with a step, comma-separated "
                  "(e.g. 150-160,0-/100)");
  cmd->add_flag("!--no-progress", args->progress, "No progress bar");
  cmd->callback([args] { run_sequence(*args); });
}

}  // namespace kazeslam::cli
