// kazeslam run: EKF MonoSLAM on an image sequence - the TUM trajectory, per-frame statistics and, when the
// sequence has ground truth, the absolute trajectory error.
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
#include "run_sequence.hpp"
#include "trajectory_plot.hpp"
#include "kazeslam/eval/ate.hpp"
#include "kazeslam/io/sequence.hpp"
#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/detector.hpp"
#include "kazeslam/slam/tracker.hpp"
#include "timing.hpp"

namespace kazeslam::cli {

namespace {

struct FrameRecord {
  slam::FrameStats stats;
  std::size_t detections = 0;
  double detect_ms = 0.0;
};

void write_stats_csv(const std::string& path, const std::vector<FrameRecord>& frames) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "frame,timestamp,dt_ticks,features,inverse_depth,xyz,state_dimension,detections,predicted,searched,matched,"
         "low_innovation_inliers,rescued,added,deleted,converted,hypotheses,detect_ms,map_ms,prediction_ms,"
         "measurement_ms,matching_ms,ransac_ms,low_update_ms,rescue_ms,high_update_ms,filter_ms,degraded,lost,issues\n"
      << std::setprecision(17);
  for (const FrameRecord& f : frames) {
    const slam::FrameStats& s = f.stats;
    const slam::StageTimes& t = s.times;
    out << s.frame << ',' << s.timestamp << ',' << std::setprecision(6) << s.dt_ticks << ',' << s.features << ','
        << s.inverse_depth_features << ',' << s.xyz_features << ',' << s.state_dimension << ',' << f.detections << ','
        << s.predicted << ',' << s.searched << ',' << s.matched << ',' << s.low_innovation_inliers << ',' << s.rescued
        << ',' << s.added << ',' << s.deleted << ',' << s.converted << ',' << s.hypotheses << ',' << f.detect_ms << ','
        << t.map_management << ',' << t.prediction << ',' << t.measurement_prediction << ',' << t.matching << ','
        << t.ransac << ',' << t.low_innovation_update << ',' << t.rescue << ',' << t.high_innovation_update << ','
        << t.total << ',' << s.degraded << ',' << s.lost << ',' << s.issues.to_string() << '\n'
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

}  // namespace

void run_sequence(const RunArgs& args) {
  // The arguments first, the files after.
  slam::DetectorSettings detector_settings;
  detector_settings.akaze_backend = scalespace::parse_backend(args.backend);
  detector_settings.threads = args.threads;
  const std::unique_ptr<slam::Detector> detector = slam::make_detector(args.detector, detector_settings);

  io::SequenceOptions sequence_options;
  if (!args.calibration_yaml.empty()) sequence_options.calibration = io::read_calibration_yaml(args.calibration_yaml);
  if (!args.preset.empty()) sequence_options.calibration = io::calibration_preset(args.preset);
  const std::unique_ptr<io::Sequence> sequence = io::open_sequence(args.sequence, sequence_options);
  if (sequence->size() == 0) throw std::runtime_error("sequence " + args.sequence + " holds no frames");
  const io::Calibration& calibration = *sequence->calibration();

  slam::TrackerOptions options;
  // One tick is one frame of the camera's nominal rate, as in the reference (its noise values are per frame).
  if (calibration.fps > 0.0) options.tick_seconds = 1.0 / calibration.fps;
  slam::Tracker tracker(slam::intrinsics_of(calibration), options);

  eval::Trajectory trajectory;
  std::vector<FrameRecord> frames;
  double processing_ms = 0.0;
  for (std::size_t i = 0; i < sequence->size(); ++i) {
    // A missing or undecodable image becomes an empty frame, which the tracker reports as a bad image.
    const io::FrameLoad load = sequence->try_load(i);
    const Timer frame_time;
    FrameRecord record;
    std::vector<cv::KeyPoint> detections;
    if (load) {
      const Timer detect_time;
      detections = detector->detect(load.image);
      record.detect_ms = detect_time.ms();
    }
    record.detections = detections.size();
    const slam::FrameResult result = tracker.process(load.image, sequence->timestamp(i), detections);
    processing_ms += frame_time.ms();
    record.stats = result.stats;
    frames.push_back(record);
    trajectory.push_back({sequence->timestamp(i), result.position, result.orientation});
  }

  if (!args.trajectory_out.empty()) eval::write_tum_trajectory(args.trajectory_out, trajectory);
  if (!args.stats_csv.empty()) write_stats_csv(args.stats_csv, frames);
  if (!args.plot_png.empty() && !sequence->ground_truth()) {
    throw std::runtime_error("--plot needs ground truth, and sequence " + args.sequence + " has none");
  }

  std::size_t lost = 0, degraded = 0;
  for (const FrameRecord& f : frames) {
    lost += f.stats.lost;
    degraded += f.stats.degraded;
  }
  const std::size_t tracked = frames.size() - lost - degraded;
  const double fps = processing_ms > 0.0 ? 1000.0 * static_cast<double>(frames.size()) / processing_ms : 0.0;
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

  if (args.json) {
    std::cout << "{\"sequence\":\"" << json_escape(sequence->name()) << "\",\"detector\":\"" << args.detector
              << "\",\"frames\":" << frames.size() << ",\"tracked_frames\":" << tracked
              << ",\"degraded_frames\":" << degraded << ",\"lost_frames\":" << lost << ",\"fps\":" << std::setprecision(6)
              << fps << ",\"ate_se3_rmse\":" << number_or_null(ate_se3) << ",\"ate_sim3_rmse\":" << number_or_null(ate_sim3)
              << ",\"sim3_scale\":"
              << number_or_null(evaluation ? std::optional(evaluation->sim3.statistics.scale) : std::nullopt)
              << ",\"associated_poses\":" << (evaluation ? evaluation->pairs.size() : 0) << "}\n";
    return;
  }
  std::cout << "sequence:  " << sequence->name() << " (" << frames.size() << " frames, calibration "
            << sequence->calibration_source() << ")\n"
            << "detector:  " << args.detector << "\n"
            << "frames:    " << tracked << " tracked, " << degraded << " degraded, " << lost << " lost\n"
            << std::fixed << std::setprecision(1) << "speed:     " << fps << " frames/s (detection and filter)\n";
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
}

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "EKF MonoSLAM (inverse depth, active search, 1-point RANSAC) on an image "
                                            "sequence; ATE when it has ground truth");
  cmd->add_option("--sequence", args->sequence, "TUM RGB-D or EuRoC folder, folder of images, or video file")->required();
  CLI::Option* calib = cmd->add_option("--calib", args->calibration_yaml, "Calibration YAML in ORB-SLAM's layout");
  cmd->add_option("--preset", args->preset, "Calibration preset: fr1, fr2, fr3")->excludes(calib);
  cmd->add_option("--detector", args->detector, "Detector of new features: akaze, fast, orb, harris")->capture_default_str();
  cmd->add_option("--backend", args->backend, "AKAZE backend: reference or cpu")->capture_default_str();
  cmd->add_option("--threads", args->threads, "AKAZE threads (0: every core)")->capture_default_str();
  cmd->add_option("--out", args->trajectory_out, "Write the estimated trajectory (TUM format)");
  cmd->add_option("--stats", args->stats_csv, "Write per-frame statistics (CSV)");
  cmd->add_option("--plot", args->plot_png, "Write the top view and error plot (needs ground truth)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([args] { run_sequence(*args); });
}

}  // namespace kazeslam::cli
