// kazeslam render: a synthetic TUM RGB-D sequence (motion-blurred grey frames of a textured room, exact
// ground truth) along a recorded trajectory or the built-in hand-held path.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "commands.hpp"
#include "kazeslam/io/calibration.hpp"
#include "kazeslam/io/sequence.hpp"
#include "kazeslam/render/sequence.hpp"
#include "options_cli.hpp"
#include "timing.hpp"

namespace kazeslam::cli {

namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string trajectory;
  std::string timestamps;
  std::string out;
  std::string calib_yaml;
  std::string preset = "fr1";
  std::string frame_format = "png";
  double duration_s = 30.0;
  render::RenderOptions options;
};

// The stamps of a TUM image list (rgb.txt or associations); its image files need not exist.
std::vector<double> read_image_stamps(const std::string& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error("timestamps file not found: " + path);
  io::SequenceOptions options;
  options.require_calibration = false;
  return io::open_tum_sequence(path, options)->timestamps();
}

// "[=====>     ] 120/1000  4.1 frames/s  3m35s left" on one terminal line, redrawn in place.
class ProgressBar {
 public:
  void operator()(int done, int total) const {
    constexpr int kWidth = 30;
    const double seconds = timer_.ms() / 1000.0;
    const double rate = done / std::max(seconds, 1e-9);
    const int filled = done * kWidth / std::max(total, 1);
    const auto left = static_cast<long long>((total - done) / std::max(rate, 1e-9));
    std::ostringstream line;
    line << "\r[" << std::string(static_cast<std::size_t>(filled), '=') << (done < total ? ">" : "=")
         << std::string(static_cast<std::size_t>(kWidth - filled), ' ') << "] " << done << '/' << total << "  "
         << std::fixed << std::setprecision(1) << rate << " frames/s  " << left / 60 << 'm' << std::setw(2)
         << std::setfill('0') << left % 60 << "s left  ";
    std::cerr << line.str() << (done == total ? "\n" : "") << std::flush;
  }

 private:
  Timer timer_;
};

void run(RenderArgs& args) {
  render::RenderOptions& options = args.options;
  options.frame_format = render::parse_frame_format(args.frame_format);
  options.calibration =
      args.calib_yaml.empty() ? io::calibration_preset(args.preset) : io::read_calibration_yaml(args.calib_yaml);

  eval::Trajectory trajectory;
  std::string source;
  if (args.trajectory.empty()) {
    trajectory = render::procedural_trajectory(args.duration_s, options.seed);
    source = "the built-in hand-held path (" + std::to_string(static_cast<int>(args.duration_s)) + " s)";
  } else {
    trajectory = eval::read_tum_trajectory(args.trajectory);
    if (trajectory.size() < 2) {
      throw std::runtime_error("trajectory file " + args.trajectory + " holds fewer than two poses");
    }
    source = args.trajectory;
  }

  std::vector<double> requested;
  if (!args.timestamps.empty()) {
    requested = read_image_stamps(args.timestamps);
    const std::vector<double> kept = [&] {
      try {
        return render::frame_stamps(trajectory, requested, options.calibration.fps);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error("timestamps file " + args.timestamps + ": " + e.what() + " of " + source);
      }
    }();
    if (kept.size() < requested.size()) {
      std::cerr << args.timestamps << ": " << requested.size() - kept.size() << " of " << requested.size()
                << " stamps lie outside the trajectory's time range and are skipped\n";
    }
  }

  const bool on_terminal = isatty(fileno(stderr)) != 0;
  const ProgressBar bar;
  const Timer timer;
  const render::SequenceSummary summary =
      render::render_sequence(trajectory, requested, options, args.out,
                              on_terminal ? render::ProgressCallback(std::cref(bar)) : render::ProgressCallback());
  const double seconds = timer.ms() / 1000.0;
  std::cout << "rendered " << summary.frames << " frames of " << options.width << "x" << options.height << " along "
            << source << " into " << args.out << "\n"
            << std::fixed << std::setprecision(2) << seconds << " s, " << summary.frames / seconds
            << " frames/s; exposure " << options.exposure_s * 1000.0 << " ms: " << std::setprecision(1)
            << static_cast<double>(summary.subframes) / summary.frames
            << " sub-frames per frame on average, longest blur " << summary.max_blur_px << " px\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  render::RenderOptions& options = args->options;
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a synthetic TUM RGB-D sequence (motion blur, noise, exact ground truth) along a trajectory");
  CLI::Option* trajectory =
      cmd->add_option("--trajectory", args->trajectory,
                      "Camera trajectory (TUM groundtruth.txt); without it, a built-in hand-held path");
  cmd->add_option("--timestamps", args->timestamps,
                  "TUM rgb.txt whose stamps to render (clipped to the trajectory); default: 30 Hz")
      ->needs(trajectory);
  cmd->add_option("--out", args->out, "Output folder (rgb/, rgb.txt, groundtruth.txt, calibration.yaml)")->required();
  cmd->add_option("--width", options.width, "Image width; the calibration is rescaled to it")->capture_default_str();
  cmd->add_option("--height", options.height, "Image height")->capture_default_str();
  CLI::Option* calib = cmd->add_option("--calib", args->calib_yaml, "Camera calibration (ORB-SLAM YAML layout)");
  cmd->add_option("--preset", args->preset, "TUM camera: fr1 | fr2 | fr3")->capture_default_str()->excludes(calib);
  cmd->add_option("--exposure", options.exposure_s, "Exposure time in seconds (motion blur; 0: sharp)")
      ->capture_default_str();
  cmd->add_option("--noise", options.noise_sigma, "Gaussian noise sigma in grey levels")->capture_default_str();
  cmd->add_option("--seed", options.seed, "Seed of the scene, the noise and the built-in path")
      ->check(seed_range())
      ->capture_default_str();
  cmd->add_option("--max-frames", options.max_frames, "Render at most the first N frames (0: all)")
      ->capture_default_str();
  cmd->add_option("--textures", options.textures_dir, "Folder of photographs for the walls (default: opencv-doc)");
  cmd->add_option("--duration", args->duration_s, "Length of the built-in path in seconds")
      ->capture_default_str()
      ->excludes(trajectory);
  cmd->add_option("--blur-step", options.max_blur_step_px,
                  "Largest image motion between consecutive sub-frames, pixels")
      ->capture_default_str();
  cmd->add_option("--max-subframes", options.max_subframes, "Most sub-frames per frame")->capture_default_str();
  cmd->add_option("--format", args->frame_format,
                  "Frame files: png (TUM's) or pgm (uncompressed: reads 100 times faster, 1.5 times the space)")
      ->check(CLI::IsMember({"png", "pgm"}))
      ->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace kazeslam::cli
