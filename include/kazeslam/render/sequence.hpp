// Synthetic TUM RGB-D sequences: motion-blurred, noisy frames of a textured room rendered along a camera
// trajectory, with the exact poses at the frame stamps as ground truth.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "kazeslam/eval/trajectory.hpp"
#include "kazeslam/io/calibration.hpp"

namespace kazeslam::render {

// How the frames are stored. PNG is TUM's own format; a PGM is read 100 times faster (0.03 ms against
// 3.1 ms for a 640x480 frame on the AMD VM of docs/performance.md, where PNG's inflate and unfiltering
// would take most of a core at 300 frames per second) for 1.5 times the space.
enum class FrameFormat { Png, Pgm };

// "png" or "pgm"; throws std::invalid_argument for anything else.
FrameFormat parse_frame_format(const std::string& name);

struct RenderOptions {
  int width = 640;
  int height = 480;
  // Intrinsics are rescaled when its size differs from width x height (resized_calibration()); its fps is
  // the frame rate when no stamps are given, and the written Camera.fps.
  io::Calibration calibration = io::calibration_preset("fr1");
  double exposure_s = 0.02;            // motion blur: shutter open over [stamp - exposure/2, stamp + exposure/2]
  double noise_sigma = 2.0;            // additive Gaussian noise, grey levels
  std::uint64_t seed = 1;              // the scene (furniture, materials) and the noise
  int max_frames = 0;                  // render at most the first N stamps; 0: all
  std::filesystem::path textures_dir;  // photographs for the walls; empty: the opencv-doc samples
  double max_blur_step_px = 1.0;       // sub-frames per frame: consecutive ones at most this far apart...
  int max_subframes = 64;              // ...up to this many
  FrameFormat frame_format = FrameFormat::Png;
};

struct SequenceSummary {
  int frames = 0;
  long long subframes = 0;   // rendered in all
  double max_blur_px = 0.0;  // longest estimated blur path of any frame
};

// Called after each frame with (frames done, frames in all).
using ProgressCallback = std::function<void(int, int)>;

// The stamps to render, rounded to microseconds (the precision of the written files): `requested` (e.g. the
// stamps of a TUM rgb.txt) without those outside the trajectory's time range, or, when `requested` is
// empty, one stamp every 1/fps seconds from the trajectory's first stamp to its last. Throws
// std::invalid_argument when the trajectory has fewer than two poses, fps is not positive, or no requested
// stamp lies within the trajectory.
std::vector<double> frame_stamps(const eval::Trajectory& trajectory, const std::vector<double>& requested, double fps);

// Renders the frames at frame_stamps(trajectory, stamps, calibration fps) (at most max_frames of them) into
// `out_dir`, in the TUM RGB-D layout:
//   rgb/<stamp>.png   8-bit grey PNG per frame (.pgm with FrameFormat::Pgm), the stamp with 6 decimals
//   rgb.txt           `timestamp rgb/<stamp>.png`
//   groundtruth.txt   the pose at every frame stamp and the trajectory's own poses between the first and the
//                     last frame, camera-to-world (TUM: optical centre, x right, y down, z forward)
//   calibration.yaml  the camera in ORB-SLAM's settings layout (io::write_calibration_yaml)
// The room is built around the whole trajectory, so a render limited by max_frames shows the same scene.
// The frames of an earlier render into `out_dir` are removed first (those its rgb.txt lists).
// Throws std::invalid_argument for bad options or stamps, std::runtime_error naming the path when `out_dir`
// cannot be created or a file cannot be written, when it holds a sequence that this renderer did not
// write, or when the textures cannot be loaded.
SequenceSummary render_sequence(const eval::Trajectory& trajectory, const std::vector<double>& stamps,
                                const RenderOptions& options, const std::filesystem::path& out_dir,
                                const ProgressCallback& progress = {});

// A hand-held-like path for when no recorded trajectory is at hand: 100 Hz poses over `duration_s` seconds
// from stamp 0, z up, the camera at about 1.5 m looking roughly horizontally; smooth wandering of position
// (about +-0.6 m) and heading, a small tremor, and every few seconds a fast turn of 40-90 degrees (up to
// about 150 deg/s). The same seed gives the same path. Throws std::invalid_argument for a duration below
// one second or above kMaxProceduralSeconds (an hour: 360 000 poses; longer ones were only ever typos).
inline constexpr double kMaxProceduralSeconds = 3600.0;
eval::Trajectory procedural_trajectory(double duration_s, std::uint64_t seed);

}  // namespace kazeslam::render
