// The per-frame tracking overlay of the paper's Fig. 3 (detections, the 95% search ellipse of every
// predicted feature and where it was found, coloured by what matching and 1-point RANSAC made of it, and a
// legend with the frame's counts and state), and OverlaySink, which sends overlays to PNG files, a video
// and a live window.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/tracker.hpp"

namespace kazeslam::viz {

struct OverlayOptions {
  // The overlay is the image resized by this factor; marks, lines and text keep their size in overlay
  // pixels, so 2 makes a 320x240 camera legible.
  double scale = 1.0;
  bool draw_detections = true;
  bool draw_search_ellipses = true;
  bool draw_legend = true;  // a darkened band at the top: frame, state, counts per outcome, colour key
  double gate_chi2 = slam::kChiSquare95TwoDof;  // the ellipse drawn is nu^T S^-1 nu = gate_chi2

  void validate() const;  // throws std::invalid_argument naming the option
};

// BGR colours, in the paper's spirit: red for the matches that updated the filter, pink for those 1-point
// RANSAC rejected. NotFound and OutsideGate share one colour: nothing usable was found in the gate.
cv::Scalar outcome_colour(slam::MatchOutcome outcome);
inline const cv::Scalar kDetectionColour{0, 200, 0};

// The overlay of one frame, BGR 8-bit of the image's size times options.scale. `image` is the frame the
// observations were measured in (grey or BGR 8-bit); `observations` and `stats` are the tracker's
// last_observations() and FrameResult::stats of that frame. Each observation is drawn as a cross at its
// prediction inside its search ellipse (from innovation_covariance), with a dot at the measured pixel joined
// to the prediction by its innovation; inliers are drawn last, on top. Anything non-finite, and points
// outside the image, are skipped: an observation predicted outside is not drawn at all, a measurement or a
// detection outside is left out. Throws std::invalid_argument for an empty image or one of another type
// (naming it) and for invalid options.
cv::Mat draw_tracking_overlay(const cv::Mat& image, std::span<const cv::KeyPoint> detections,
                              std::span<const slam::FeatureObservation> observations,
                              const slam::FrameStats& stats, const OverlayOptions& options = {});

// Whether a window can be shown: DISPLAY is set and not empty. Debian's highgui is Qt 5 with only the X11
// (xcb) platform, which aborts the process (it does not throw) when it cannot reach the display, so this
// must come first; a Wayland session needs XWayland, which sets DISPLAY.
bool display_available();

struct OverlaySinkOptions {
  std::filesystem::path directory;  // one overlay_file_name(frame) per frame, created if missing; empty = none
  std::filesystem::path video;      // MJPG (an .avi works with Debian's OpenCV); its folder is created; empty = none
  double video_fps = 30.0;
  bool window = false;  // a live window, shown only when display_available()

  void validate() const;  // throws std::invalid_argument naming the option
};

// "frame_000123.png": six digits, so that the files of up to a million frames sort in frame order.
std::string overlay_file_name(std::size_t frame);

class OverlaySink {
 public:
  // Creates the folders. Throws std::invalid_argument for invalid options and std::runtime_error naming the
  // folder when one cannot be created.
  explicit OverlaySink(OverlaySinkOptions options);
  ~OverlaySink();
  OverlaySink(const OverlaySink&) = delete;
  OverlaySink& operator=(const OverlaySink&) = delete;

  // Sends the overlay of frame `frame` (BGR 8-bit) to every output. The video is opened on the first call
  // and takes that overlay's size, which every later one must have. Throws std::invalid_argument for an
  // overlay of another type or size and std::runtime_error naming the file that cannot be written or opened.
  void write(std::size_t frame, const cv::Mat& overlay);

  bool shows_window() const { return shows_window_; }

 private:
  void append_to_video(std::size_t frame, const cv::Mat& overlay);

  OverlaySinkOptions options_;
  cv::VideoWriter video_;  // opened by the first write()
  cv::Size video_frame_size_;
  bool shows_window_ = false;
};

}  // namespace kazeslam::viz
