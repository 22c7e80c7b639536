// kazeslam demo: the whole system on an embedded default, with no downloads — render a short motion-blurred
// sequence along the built-in hand-held path (textured with opencv-doc's photographs), track it with
// AKAZE-fed EKF MonoSLAM, print the ATE and draw the trajectory.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "kazeslam/io/calibration.hpp"
#include "kazeslam/render/sequence.hpp"
#include "kazeslam/slam/detector.hpp"
#include "options_cli.hpp"
#include "run_sequence.hpp"

namespace kazeslam::cli {

namespace {

struct DemoArgs {
  std::string out = "kazeslam_demo";
  double duration_s = 6.0;
  double exposure_s = 0.01;
  std::string detector = "akaze";
  std::uint64_t seed = 1;
};

void run(const DemoArgs& args) {
  namespace fs = std::filesystem;
  const fs::path out(args.out);
  const fs::path sequence = out / "sequence";
  slam::make_detector(args.detector);  // an unknown name is refused before the render, not after it
  render::RenderOptions options;
  options.calibration = io::calibration_preset("fr1");
  options.exposure_s = args.exposure_s;
  options.seed = args.seed;
  const eval::Trajectory path = render::procedural_trajectory(args.duration_s, args.seed);
  std::cout << "rendering " << args.duration_s << " s of a hand-held path at 30 Hz, 640x480, exposure "
            << args.exposure_s * 1000.0 << " ms into " << sequence.string() << " ...\n";
  const render::SequenceSummary summary = render::render_sequence(path, {}, options, sequence);
  std::cout << "rendered " << summary.frames << " frames (longest blur " << summary.max_blur_px << " px)\n\n";

  RunArgs run_args;
  run_args.sequence = sequence.string();
  run_args.detector = args.detector;
  run_args.trajectory_out = (out / "trajectory.txt").string();
  run_args.stats_csv = (out / "stats.csv").string();
  run_args.plot_png = (out / "trajectory.png").string();
  run_sequence(run_args);
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "Render a short blurred sequence, track it with AKAZE + EKF MonoSLAM, "
                                             "print the ATE and draw the trajectory (no downloads)");
  cmd->add_option("--out", args->out, "Output folder (sequence, trajectory, statistics, plot)")->capture_default_str();
  cmd->add_option("--duration", args->duration_s, "Seconds of the built-in path")->capture_default_str();
  cmd->add_option("--exposure", args->exposure_s, "Exposure time in seconds (motion blur)")->capture_default_str();
  cmd->add_option("--detector", args->detector, "akaze, fast, orb or harris")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the scene, the noise and the path")
      ->check(seed_range())
      ->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace kazeslam::cli
