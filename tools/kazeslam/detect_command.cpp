// kazeslam detect: keypoints of one image, timed over repeated detections.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "kazeslam/io/image_file.hpp"
#include "kazeslam/scalespace/detector.hpp"
#include "options_cli.hpp"
#include "timing.hpp"

namespace kazeslam::cli {

namespace {

struct DetectArgs {
  std::string image = std::string(KAZESLAM_OPENCV_SAMPLES_DIR) + "/graf1.png";
  std::string backend = "cpu";
  std::string device;
  std::string opencl_schedule = "auto";
  int threads = 0;
  int width = 0;
  int height = 0;
  int repeat = 10;
  std::string keypoints_csv;
  std::string draw_png;
  bool json = false;
  DetectorOptionsCli detector;
};

cv::Mat load_image(const DetectArgs& args) {
  if (!std::filesystem::exists(args.image)) throw std::runtime_error("image not found: " + args.image);
  cv::Mat grey = io::read_image(args.image, cv::IMREAD_GRAYSCALE);
  if (args.width == 0 && args.height == 0) return grey;
  if (args.width <= 0 || args.height <= 0) {
    throw std::invalid_argument("--width and --height go together and must be positive, got " +
                                std::to_string(args.width) + "x" + std::to_string(args.height));
  }
  cv::resize(grey, grey, cv::Size(args.width, args.height), 0, 0, cv::INTER_AREA);
  return grey;
}

void write_csv(const std::string& path, const scalespace::Keypoints& keypoints) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "x,y,size,response,octave,level\n" << std::setprecision(9);
  for (const auto& kp : keypoints) {
    out << kp.x << ',' << kp.y << ',' << kp.size << ',' << kp.response << ',' << kp.octave << ',' << kp.level << '\n';
  }
  if (!out) throw std::runtime_error("error while writing " + path);
}

void draw(const std::string& path, const cv::Mat& grey, const scalespace::Keypoints& keypoints) {
  cv::Mat canvas;
  cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
  for (const auto& kp : keypoints) {
    const cv::Scalar colour = cv::Scalar(0, 255 - 50 * (kp.octave % 4), 60 * (kp.octave % 4));
    cv::circle(canvas, cv::Point2f(kp.x, kp.y), std::max(1, static_cast<int>(kp.size / 2)), colour, 1, cv::LINE_AA);
  }
  io::write_image(path, canvas);
}

void run(const DetectArgs& args) {
  if (args.repeat < 1) throw std::invalid_argument("--repeat must be at least 1");
  const cv::Mat grey = load_image(args);
  const scalespace::BackendKind backend = scalespace::parse_backend(args.backend);
  scalespace::OpenClOptions opencl;
  opencl.device = args.device;
  opencl.schedule = scalespace::parse_opencl_schedule(args.opencl_schedule);
  scalespace::Detector detector(args.detector.finish(), backend, args.threads, opencl);
  const std::string resolved(scalespace::to_string(detector.backend_kind()));

  scalespace::Keypoints keypoints = detector.detect(grey);  // warm-up: plan, buffers, caches
  std::vector<double> ms;
  std::vector<scalespace::StageTimes> stages;
  for (int i = 0; i < args.repeat; ++i) {
    const Timer timer;
    keypoints = detector.detect(grey);
    ms.push_back(timer.ms());
    stages.push_back(detector.last_times());
  }
  const Summary summary = summarise(ms);
  const scalespace::StageTimes median_stages = median_stage_times(stages);
  const int threads = args.threads > 0 ? args.threads : tbb_default_threads();

  if (!args.keypoints_csv.empty()) write_csv(args.keypoints_csv, keypoints);
  if (!args.draw_png.empty()) draw(args.draw_png, grey, keypoints);

  if (args.json) {
    std::cout << std::setprecision(6) << "{\"image\":\"" << json_escape(args.image) << "\",\"keypoints\":"
              << keypoints.size() << ",\"median_ms\":" << summary.median << ",\"min_ms\":" << summary.min
              << ",\"max_ms\":" << summary.max << ",\"repeat\":" << args.repeat << ",\"backend\":\"" << resolved
              << "\",\"threads\":" << threads << ",\"simd\":\"" << scalespace::cpu_simd_target()
              << "\",\"backend_description\":\"" << json_escape(detector.backend_description())
              << "\",\"width\":" << grey.cols << ",\"height\":" << grey.rows
              << ",\"contrast_factor\":" << detector.backend().contrast_factor()
              << ",\"stages_ms\":" << stage_times_json(median_stages) << "}\n";
    return;
  }
  std::cout << args.image << " (" << grey.cols << "x" << grey.rows << "): " << keypoints.size() << " keypoints\n"
            << "backend " << detector.backend_description() << ", " << threads << " thread(s), SIMD "
            << scalespace::cpu_simd_target()
            << ": median " << std::fixed << std::setprecision(2) << summary.median << " ms (min " << summary.min
            << ", max " << summary.max << ") over " << args.repeat << " runs\n"
            << "stages (median ms): " << stage_times_text(median_stages) << "\n";
  if (!args.draw_png.empty()) std::cout << "keypoints drawn to " << args.draw_png << "\n";
  if (!args.keypoints_csv.empty()) std::cout << "keypoints written to " << args.keypoints_csv << "\n";
}

}  // namespace

void add_detect_command(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* cmd = app.add_subcommand("detect", "Detect AKAZE keypoints in an image and time the detection");
  cmd->add_option("image", args->image, "Image file (default: graf1.png from opencv-doc)")->capture_default_str();
  cmd->add_option("--backend", args->backend, "reference | cpu | opencl | auto (an OpenCL GPU if any, else cpu)")
      ->capture_default_str();
  cmd->add_option("--device", args->device,
                  "OpenCL device: INDEX (as clinfo -l lists them) or part of its name; default "
                  "$KAZESLAM_OPENCL_DEVICE, else the first GPU, else the first device");
  cmd->add_option("--opencl-schedule", args->opencl_schedule,
                  "auto (bands on CPU devices, images elsewhere) | bands (a work-item per band of rows) | images "
                  "(a launch per pass over the whole image)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0, scalespace::Detector::kMaxThreads))
      ->capture_default_str();
  cmd->add_option("--width", args->width, "Resize (area) to this width first");
  cmd->add_option("--height", args->height, "Resize (area) to this height first");
  cmd->add_option("--repeat", args->repeat, "Timed detections after one warm-up")->capture_default_str();
  cmd->add_option("--keypoints", args->keypoints_csv, "Write the keypoints as CSV");
  cmd->add_option("--draw", args->draw_png, "Write a PNG with the keypoints drawn");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  args->detector.add_to(*cmd);
  cmd->callback([args] { run(*args); });
}

}  // namespace kazeslam::cli
