#include "kazeslam/render/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <locale>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "kazeslam/io/image_file.hpp"
#include "kazeslam/render/camera.hpp"
#include "kazeslam/render/renderer.hpp"
#include "kazeslam/render/scene.hpp"
#include "kazeslam/render/texture.hpp"

namespace kazeslam::render {

namespace fs = std::filesystem;

FrameFormat parse_frame_format(const std::string& name) {
  if (name == "png") return FrameFormat::Png;
  if (name == "pgm") return FrameFormat::Pgm;
  throw std::invalid_argument("frame format '" + name + "' (expected png or pgm)");
}

namespace {

long long microseconds(double stamp) { return std::llround(stamp * 1e6); }

double round_to_microseconds(double stamp) { return static_cast<double>(microseconds(stamp)) / 1e6; }

std::string format_stamp(double stamp) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::fixed << std::setprecision(6) << stamp;
  return out.str();
}

std::string range_text(const eval::Trajectory& trajectory) {
  return "[" + format_stamp(trajectory.front().stamp) + ", " + format_stamp(trajectory.back().stamp) + "]";
}

void validate(const RenderOptions& options) {
  const auto fail = [](const std::string& message) { throw std::invalid_argument("render options: " + message); };
  if (!(options.exposure_s >= 0.0 && std::isfinite(options.exposure_s))) {
    fail("exposure must be zero or positive and finite, got " + std::to_string(options.exposure_s) + " s");
  }
  if (!(options.noise_sigma >= 0.0 && std::isfinite(options.noise_sigma))) {
    fail("noise sigma must be zero or positive and finite, got " + std::to_string(options.noise_sigma));
  }
  if (options.max_frames < 0) fail("max frames must be zero (all) or positive");
  if (!(options.max_blur_step_px > 0.0)) fail("max blur step must be positive");
  if (options.max_subframes < 1) fail("max subframes must be at least 1");
}

// The trajectory's own poses between the first and last frame, and the interpolated pose at every frame
// stamp (which replaces an own pose in the same microsecond, the precision of the file).
eval::Trajectory ground_truth_at(const eval::Trajectory& trajectory, const std::vector<double>& stamps) {
  std::map<long long, eval::StampedPose> by_microsecond;
  for (const eval::StampedPose& pose : trajectory) {
    if (pose.stamp >= stamps.front() && pose.stamp <= stamps.back()) by_microsecond[microseconds(pose.stamp)] = pose;
  }
  for (double stamp : stamps) by_microsecond[microseconds(stamp)] = *eval::interpolate(trajectory, stamp);
  eval::Trajectory ground_truth;
  ground_truth.reserve(by_microsecond.size());
  for (const auto& [key, pose] : by_microsecond) ground_truth.push_back(pose);
  return ground_truth;
}

constexpr const char* kRgbListHeader = "# color images (rendered by kazeslam render)";

// A folder that holds an earlier render loses that render's frames, so that a shorter or re-formatted
// render leaves no stale frames beside its list; a sequence that this renderer did not write is refused
// rather than mixed with. Only the files the old list names, inside rgb/, are removed.
void clear_earlier_render(const fs::path& out_dir) {
  const fs::path list_path = out_dir / "rgb.txt";
  if (!fs::exists(list_path)) return;
  std::ifstream list(list_path);
  std::string line;
  if (!std::getline(list, line) || line != kRgbListHeader) {
    throw std::runtime_error("output directory " + out_dir.string() + " holds a sequence that kazeslam render " +
                             "did not write (" + list_path.string() + "): choose another --out");
  }
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string stamp, name;
    if (!(fields >> stamp >> name) || name.rfind("rgb/", 0) != 0 || name.find("..") != std::string::npos) continue;
    std::error_code ignored;  // a frame already gone is what we want
    fs::remove(out_dir / name, ignored);
  }
}

void write_rgb_list(const fs::path& path, const std::vector<std::string>& names, const std::vector<double>& stamps) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write image list " + path.string());
  out.imbue(std::locale::classic());
  out << kRgbListHeader << "\n# timestamp filename\n";
  for (std::size_t i = 0; i < names.size(); ++i) out << format_stamp(stamps[i]) << ' ' << names[i] << '\n';
  out.flush();
  if (!out) throw std::runtime_error("error while writing image list " + path.string());
}

}  // namespace

std::vector<double> frame_stamps(const eval::Trajectory& trajectory, const std::vector<double>& requested, double fps) {
  if (trajectory.size() < 2) throw std::invalid_argument("a trajectory to render needs at least two poses");
  const double first = trajectory.front().stamp;
  const double last = trajectory.back().stamp;
  std::vector<double> stamps;
  if (requested.empty()) {
    if (!(fps > 0.0)) throw std::invalid_argument("the frame rate must be positive");
    for (long long k = 0;; ++k) {
      const double stamp = round_to_microseconds(first + static_cast<double>(k) / fps);
      if (stamp > last) break;
      if (stamp >= first) stamps.push_back(stamp);
    }
  } else {
    for (double stamp : requested) {
      const double rounded = round_to_microseconds(stamp);
      if (rounded >= first && rounded <= last) stamps.push_back(rounded);
    }
  }
  if (stamps.empty()) {
    throw std::invalid_argument("no frame stamp lies within the trajectory's time range " + range_text(trajectory));
  }
  return stamps;
}

SequenceSummary render_sequence(const eval::Trajectory& trajectory, const std::vector<double>& stamps,
                                const RenderOptions& options, const fs::path& out_dir,
                                const ProgressCallback& progress) {
  validate(options);
  const io::Calibration calibration = resized_calibration(options.calibration, options.width, options.height);
  std::vector<double> frames = frame_stamps(trajectory, stamps, calibration.fps);
  if (options.max_frames > 0 && frames.size() > static_cast<std::size_t>(options.max_frames)) {
    frames.resize(static_cast<std::size_t>(options.max_frames));
  }
  std::vector<Texture> textures = load_textures(options.textures_dir);

  // The files that do not depend on the images before the long part, so that an unwritable folder fails
  // at once.
  clear_earlier_render(out_dir);
  io::create_directories(out_dir / "rgb", "output directory");
  io::write_calibration_yaml(out_dir / "calibration.yaml", calibration);
  eval::write_tum_trajectory(out_dir / "groundtruth.txt", ground_truth_at(trajectory, frames));

  const CameraModel camera(calibration);
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(trajectory.size());
  for (const eval::StampedPose& pose : trajectory) positions.push_back(pose.position);
  const Scene scene = make_room_scene(positions, std::move(textures), options.seed);

  const FrameRenderer renderer(scene, camera);
  ExposureSettings exposure;
  exposure.exposure_s = options.exposure_s;
  exposure.noise_sigma = options.noise_sigma;
  exposure.seed = options.seed;
  exposure.max_blur_step_px = options.max_blur_step_px;
  exposure.max_subframes = options.max_subframes;
  SequenceSummary summary;
  std::vector<std::string> names;
  const std::string extension = options.frame_format == FrameFormat::Pgm ? ".pgm" : ".png";
  for (double stamp : frames) {
    const RenderedFrame frame = renderer.render(trajectory, stamp, exposure);
    names.push_back("rgb/" + format_stamp(stamp) + extension);
    io::write_image(out_dir / names.back(), frame.image);
    ++summary.frames;
    summary.subframes += frame.subframes;
    summary.max_blur_px = std::max(summary.max_blur_px, frame.blur_px);
    if (progress) progress(summary.frames, static_cast<int>(frames.size()));
  }
  write_rgb_list(out_dir / "rgb.txt", names, frames);
  return summary;
}

}  // namespace kazeslam::render
