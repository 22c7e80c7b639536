// kazeslam sequence: what a dataset holds as kazeslam reads it (layout, frames, timing, calibration, missing
// images, ground truth), to check a dataset before running on it.
#include <array>
#include <charconv>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "kazeslam/io/sequence.hpp"
#include "timing.hpp"

namespace kazeslam::cli {

namespace {

struct SequenceArgs {
  std::string path;
  std::string calibration;
  std::optional<double> fps;
  bool json = false;
};

// Text mode lists this many missing frames; --json lists all.
constexpr std::size_t kMissingFramesShown = 10;

// Shortest exact decimal form: stamps keep their microseconds, calibration values their digits.
std::string number(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return {buffer.data(), result.ptr};
}

std::string calibration_json(const io::Sequence& sequence) {
  const io::Calibration* c = sequence.calibration();
  if (!c) return "null";
  std::ostringstream out;
  out << "{\"fx\":" << number(c->fx) << ",\"fy\":" << number(c->fy) << ",\"cx\":" << number(c->cx)
      << ",\"cy\":" << number(c->cy) << ",\"k1\":" << number(c->k1) << ",\"k2\":" << number(c->k2)
      << ",\"p1\":" << number(c->p1) << ",\"p2\":" << number(c->p2) << ",\"k3\":" << number(c->k3)
      << ",\"width\":" << c->width << ",\"height\":" << c->height << ",\"fps\":" << number(c->fps)
      << ",\"source\":\"" << json_escape(sequence.calibration_source()) << "\"}";
  return out.str();
}

void print_json(const io::Sequence& sequence) {
  std::cout << "{\"name\":\"" << json_escape(sequence.name()) << "\",\"path\":\""
            << json_escape(sequence.path().string()) << "\",\"layout\":\"" << io::layout_name(sequence.layout())
            << "\",\"frames\":" << sequence.size() << ",\"first_stamp\":" << number(sequence.timestamps().front())
            << ",\"last_stamp\":" << number(sequence.timestamps().back())
            << ",\"duration\":" << number(sequence.duration()) << ",\"rate\":" << number(sequence.rate())
            << ",\"calibration\":" << calibration_json(sequence) << ",\"missing_frames\":[";
  for (const io::MissingFrame& missing : sequence.missing_frames()) {
    std::cout << (&missing == &sequence.missing_frames().front() ? "" : ",") << "{\"index\":" << missing.index
              << ",\"path\":\"" << json_escape(missing.path.string()) << "\"}";
  }
  std::cout << "],\"ground_truth\":";
  if (const eval::Trajectory* truth = sequence.ground_truth(); truth && !truth->empty()) {
    std::cout << "{\"poses\":" << truth->size() << ",\"first_stamp\":" << number(truth->front().stamp)
              << ",\"last_stamp\":" << number(truth->back().stamp) << '}';
  } else {
    std::cout << "null";
  }
  std::cout << "}\n";
}

void print_text(const io::Sequence& sequence) {
  std::cout << "sequence:     " << sequence.name() << " (" << sequence.path().string() << ")\n"
            << "layout:       " << io::layout_name(sequence.layout()) << '\n'
            << "frames:       " << sequence.size() << ", stamps " << number(sequence.timestamps().front()) << " .. "
            << number(sequence.timestamps().back()) << " s\n"
            << std::fixed << std::setprecision(3) << "duration:     " << sequence.duration() << " s\n"
            << "rate:         " << sequence.rate() << " Hz\n";
  if (const io::Calibration* c = sequence.calibration()) {
    std::cout << "calibration:  fx " << number(c->fx) << ", fy " << number(c->fy) << ", cx " << number(c->cx)
              << ", cy " << number(c->cy) << "; k1 " << number(c->k1) << ", k2 " << number(c->k2) << ", p1 "
              << number(c->p1) << ", p2 " << number(c->p2) << ", k3 " << number(c->k3) << "; " << c->width << 'x'
              << c->height << " at " << number(c->fps) << " Hz (" << sequence.calibration_source() << ")\n";
  } else {
    std::cout << "calibration:  none (give one with --calibration)\n";
  }
  const auto& missing = sequence.missing_frames();
  std::cout << "missing:      " << missing.size() << " frames\n";
  for (std::size_t i = 0; i < missing.size() && i < kMissingFramesShown; ++i) {
    std::cout << "  frame " << missing[i].index << ": " << missing[i].path.string() << '\n';
  }
  if (missing.size() > kMissingFramesShown) {
    std::cout << "  ... and " << missing.size() - kMissingFramesShown << " more\n";
  }
  if (const eval::Trajectory* truth = sequence.ground_truth(); truth && !truth->empty()) {
    std::cout << "ground truth: " << truth->size() << " poses, stamps " << number(truth->front().stamp) << " .. "
              << number(truth->back().stamp) << " s\n";
  } else {
    std::cout << "ground truth: none\n";
  }
}

void run(const SequenceArgs& args) {
  io::SequenceOptions options;
  options.require_calibration = false;  // inspecting: report a missing calibration instead of failing
  options.fps = args.fps;
  if (!args.calibration.empty()) {
    options.calibration = io::load_calibration(args.calibration);
    options.calibration_source = args.calibration;
  }
  const std::unique_ptr<io::Sequence> sequence = io::open_sequence(args.path, options);
  if (args.json) {
    print_json(*sequence);
  } else {
    print_text(*sequence);
  }
}

}  // namespace

void add_sequence_command(CLI::App& app) {
  auto args = std::make_shared<SequenceArgs>();
  CLI::App* cmd = app.add_subcommand("sequence", "Describe an image sequence: TUM RGB-D or EuRoC folder, folder "
                                                 "of images, or video file");
  cmd->add_option("path", args->path, "Dataset folder, TUM list file, image folder or video file")->required();
  cmd->add_option("--calibration", args->calibration, "Camera to use: a preset (fr1, fr2, fr3) or a YAML file "
                                                      "in ORB-SLAM's layout; replaces the dataset's");
  cmd->add_option("--fps", args->fps, "Frame rate of an image folder; for a video, replaces its own timing")
      ->check(CLI::Range(0.001, 100000.0));
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([args] { run(*args); });
}

}  // namespace kazeslam::cli
