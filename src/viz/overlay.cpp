// Owns the drawing of the tracking overlay (marks, search ellipses, legend layout) and the outputs an
// overlay is sent to: numbered PNG files, an MJPG video and a highgui window.
#include "kazeslam/viz/overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include "kazeslam/io/image_file.hpp"

namespace kazeslam::viz {

namespace fs = std::filesystem;
using slam::FeatureObservation;
using slam::MatchOutcome;

namespace {

// OpenCV's drawing functions take fixed-point coordinates with this many fractional bits: marks land on
// sub-pixel positions instead of jumping by whole pixels.
constexpr int kFractionBits = 4;
constexpr double kFixedPointOne = 1 << kFractionBits;
// One-pixel lines without anti-aliasing: marks stay crisp on small images and keep their exact colour.
constexpr int kLineType = cv::LINE_8;
constexpr int kMarkRadius = 2;  // overlay px: detections and measured pixels
constexpr int kCrossArm = 3;    // overlay px: predictions
// Gates this large (after a long dropout) would overflow cv::ellipse's int fixed-point axes; no image
// shows more of them than an almost straight line.
constexpr double kLargestDrawnSemiAxis = 1 << 20;  // overlay px

// Later outcomes are drawn over earlier ones, so that the matches that updated the filter stay visible.
constexpr std::array kDrawingOrder{MatchOutcome::NotSearched, MatchOutcome::NotFound,
                                   MatchOutcome::OutsideGate, MatchOutcome::Rejected,
                                   MatchOutcome::Rescued,     MatchOutcome::LowInnovationInlier};

const cv::Scalar kTextWhite{255, 255, 255};
const cv::Scalar kDegradedYellow{0, 255, 255};
const cv::Scalar kLostRed{0, 0, 255};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.4;
constexpr int kFontThickness = 1;
constexpr int kLegendMargin = 4;  // overlay px around the legend's text
constexpr int kLegendLineHeight = 14;
constexpr int kLegendBaseline = 10;  // from the top of a line: the font's cap height
constexpr int kLegendEntryGap = 10;
constexpr int kSwatchRadius = 4;
constexpr int kSwatchWidth = 2 * kSwatchRadius + 3;
// The legend band is darkened, not blanked, so that the features under it stay visible.
constexpr double kLegendBandBrightness = 0.35;

bool positive_and_finite(double value) { return value > 0.0 && std::isfinite(value); }

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string size_text(cv::Size size) { return std::to_string(size.width) + "x" + std::to_string(size.height); }

int to_fixed_point(double overlay_px) { return static_cast<int>(std::lround(overlay_px * kFixedPointOne)); }

// Image pixels to overlay pixels with cv::resize's convention (pixel centres at integers, the image's
// edges at -0.5 and size - 0.5), so that every mark stays on the pixel it belongs to at any scale.
struct ImageToOverlay {
  cv::Size image_size;
  double scale = 1.0;

  // False for NaN and infinities too: every comparison with them fails.
  bool inside_image(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= -0.5 && pixel.x() < image_size.width - 0.5 && pixel.y() >= -0.5 &&
           pixel.y() < image_size.height - 0.5;
  }

  cv::Point fixed_point(const Eigen::Vector2d& pixel) const {
    const Eigen::Vector2d overlay = (pixel.array() + 0.5) * scale - 0.5;
    return {to_fixed_point(overlay.x()), to_fixed_point(overlay.y())};
  }
};

Eigen::Vector2d keypoint_pixel(const cv::KeyPoint& keypoint) { return {keypoint.pt.x, keypoint.pt.y}; }

// A fresh BGR image of the overlay's size: the drawing never touches the caller's image.
cv::Mat bgr_canvas(const cv::Mat& image, double scale) {
  // The size cv::resize derives from the factor, checked here because it only asserts.
  const cv::Size overlay_size(cvRound(image.cols * scale), cvRound(image.rows * scale));
  if (overlay_size.empty()) {
    throw std::invalid_argument("overlay scale " + format_number(scale) + " leaves nothing of the " +
                                size_text(image.size()) + " image");
  }
  cv::Mat resized;
  // Area averaging when shrinking, so that fine texture does not alias; at scale 1 this is a copy.
  cv::resize(image, resized, cv::Size(), scale, scale, scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (resized.channels() == 3) return resized;
  cv::Mat canvas;
  cv::cvtColor(resized, canvas, cv::COLOR_GRAY2BGR);
  return canvas;
}

void draw_search_ellipse(cv::Mat& overlay, const FeatureObservation& observation, const ImageToOverlay& to_overlay,
                         double gate_chi2, const cv::Scalar& colour) {
  if (!observation.innovation_covariance.allFinite()) return;
  const slam::GateEllipse gate =
      slam::gate_ellipse(observation.predicted, observation.innovation_covariance, gate_chi2);
  const Eigen::Vector2d semi_axes = gate.semi_axes * to_overlay.scale;
  if (semi_axes.x() > kLargestDrawnSemiAxis) return;
  // cv::ellipse rounds the angle to whole degrees: under a pixel off at the tip of a semi-axis below 114 px.
  cv::ellipse(overlay, to_overlay.fixed_point(gate.centre),
              cv::Size(to_fixed_point(semi_axes.x()), to_fixed_point(semi_axes.y())),
              gate.angle * 180.0 / std::numbers::pi, 0.0, 360.0, colour, 1, kLineType, kFractionBits);
}

void draw_cross(cv::Mat& overlay, cv::Point centre, const cv::Scalar& colour) {
  const int arm = kCrossArm << kFractionBits;
  cv::line(overlay, centre - cv::Point(arm, 0), centre + cv::Point(arm, 0), colour, 1, kLineType, kFractionBits);
  cv::line(overlay, centre - cv::Point(0, arm), centre + cv::Point(0, arm), colour, 1, kLineType, kFractionBits);
}

// thickness 1: a ring (a detection), cv::FILLED: a dot (a measurement).
void draw_mark(cv::Mat& overlay, cv::Point centre, const cv::Scalar& colour, int thickness) {
  cv::circle(overlay, centre, kMarkRadius << kFractionBits, colour, thickness, kLineType, kFractionBits);
}

void draw_observation(cv::Mat& overlay, const FeatureObservation& observation, const ImageToOverlay& to_overlay,
                      const OverlayOptions& options) {
  const cv::Scalar colour = outcome_colour(observation.outcome);
  if (options.draw_search_ellipses) draw_search_ellipse(overlay, observation, to_overlay, options.gate_chi2, colour);
  const cv::Point prediction = to_overlay.fixed_point(observation.predicted);
  draw_cross(overlay, prediction, colour);
  if (observation.measured && to_overlay.inside_image(*observation.measured)) {
    const cv::Point measurement = to_overlay.fixed_point(*observation.measured);
    cv::line(overlay, prediction, measurement, colour, 1, kLineType, kFractionBits);  // the innovation
    draw_mark(overlay, measurement, colour, cv::FILLED);
  }
}

// One piece of the legend's text, with the colour it explains when it is a key.
struct LegendEntry {
  std::string text;
  cv::Scalar text_colour = kTextWhite;
  std::optional<cv::Scalar> swatch;
};

std::size_t count_of(std::span<const FeatureObservation> observations, MatchOutcome outcome) {
  return static_cast<std::size_t>(std::ranges::count(observations, outcome, &FeatureObservation::outcome));
}

LegendEntry tracking_state_entry(const slam::FrameStats& stats) {
  LegendEntry entry = stats.lost       ? LegendEntry{"LOST", kLostRed, std::nullopt}
                      : stats.degraded ? LegendEntry{"degraded", kDegradedYellow, std::nullopt}
                                       : LegendEntry{"tracking", kTextWhite, std::nullopt};
  if (stats.issues.any()) entry.text += ": " + stats.issues.to_string();
  return entry;
}

std::vector<LegendEntry> legend_entries(std::span<const cv::KeyPoint> detections,
                                        std::span<const FeatureObservation> observations,
                                        const slam::FrameStats& stats, const OverlayOptions& options) {
  const auto key = [](MatchOutcome outcome, std::size_t count, const char* name) {
    return LegendEntry{std::string(name) + " " + std::to_string(count), kTextWhite, outcome_colour(outcome)};
  };
  const std::optional<cv::Scalar> detection_swatch =
      options.draw_detections ? std::optional(kDetectionColour) : std::nullopt;
  return {
      {"frame " + std::to_string(stats.frame), kTextWhite, std::nullopt},
      tracking_state_entry(stats),
      key(MatchOutcome::LowInnovationInlier, count_of(observations, MatchOutcome::LowInnovationInlier), "inliers"),
      key(MatchOutcome::Rescued, count_of(observations, MatchOutcome::Rescued), "rescued"),
      key(MatchOutcome::Rejected, count_of(observations, MatchOutcome::Rejected), "rejected"),
      key(MatchOutcome::NotFound,
          count_of(observations, MatchOutcome::NotFound) + count_of(observations, MatchOutcome::OutsideGate),
          "not found"),
      key(MatchOutcome::NotSearched, count_of(observations, MatchOutcome::NotSearched), "not searched"),
      {"detections " + std::to_string(detections.size()), kTextWhite, detection_swatch},
  };
}

// The entries flow left to right and wrap to a new line when the next one would run off the overlay, over a
// darkened band as tall as the lines they need.
void draw_legend(cv::Mat& overlay, const std::vector<LegendEntry>& entries) {
  struct PlacedEntry {
    const LegendEntry* entry;
    cv::Point top_left;
  };
  std::vector<PlacedEntry> placed;
  cv::Point cursor(kLegendMargin, kLegendMargin);
  for (const LegendEntry& entry : entries) {
    const int width = (entry.swatch ? kSwatchWidth : 0) +
                      cv::getTextSize(entry.text, kFont, kFontScale, kFontThickness, nullptr).width;
    if (cursor.x > kLegendMargin && cursor.x + width > overlay.cols - kLegendMargin) {
      cursor = {kLegendMargin, cursor.y + kLegendLineHeight};
    }
    placed.push_back({&entry, cursor});
    cursor.x += width + kLegendEntryGap;
  }
  const int band_height = std::min(overlay.rows, cursor.y + kLegendLineHeight + kLegendMargin);
  cv::Mat band = overlay.rowRange(0, band_height);
  band *= kLegendBandBrightness;
  for (const auto& [entry, top_left] : placed) {
    cv::Point text_origin = top_left + cv::Point(0, kLegendBaseline);
    if (entry->swatch) {
      cv::circle(overlay, text_origin + cv::Point(kSwatchRadius, -kSwatchRadius), kSwatchRadius, *entry->swatch,
                 cv::FILLED, cv::LINE_AA);
      text_origin.x += kSwatchWidth;
    }
    cv::putText(overlay, entry->text, text_origin, kFont, kFontScale, entry->text_colour, kFontThickness, cv::LINE_AA);
  }
}

constexpr const char* kWindowName = "kazeslam tracking";
const int kVideoCodec = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');

}  // namespace

void OverlayOptions::validate() const {
  const auto check = [](double value, const char* name) {
    if (!positive_and_finite(value)) {
      throw std::invalid_argument(std::string("overlay option ") + name + " must be positive and finite, got " +
                                  format_number(value));
    }
  };
  check(scale, "scale");
  check(gate_chi2, "gate_chi2");
}

cv::Scalar outcome_colour(MatchOutcome outcome) {
  switch (outcome) {
    case MatchOutcome::LowInnovationInlier: return {0, 0, 255};      // red
    case MatchOutcome::Rescued: return {0, 160, 255};                // orange
    case MatchOutcome::Rejected: return {180, 105, 255};             // pink
    case MatchOutcome::NotFound:
    case MatchOutcome::OutsideGate: return {255, 150, 0};            // blue
    case MatchOutcome::NotSearched: return {150, 150, 150};          // grey
  }
  throw std::invalid_argument("unknown match outcome " + std::to_string(static_cast<int>(outcome)));
}

cv::Mat draw_tracking_overlay(const cv::Mat& image, std::span<const cv::KeyPoint> detections,
                              std::span<const FeatureObservation> observations, const slam::FrameStats& stats,
                              const OverlayOptions& options) {
  options.validate();
  if (image.empty()) throw std::invalid_argument("cannot draw the tracking overlay on an empty image");
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3) {
    throw std::invalid_argument("the tracking overlay needs a grey or BGR 8-bit image (CV_8UC1 or CV_8UC3), got " +
                                cv::typeToString(image.type()));
  }
  cv::Mat overlay = bgr_canvas(image, options.scale);
  const ImageToOverlay to_overlay{image.size(), options.scale};

  if (options.draw_detections) {
    for (const cv::KeyPoint& detection : detections) {
      const Eigen::Vector2d pixel = keypoint_pixel(detection);
      if (to_overlay.inside_image(pixel)) draw_mark(overlay, to_overlay.fixed_point(pixel), kDetectionColour, 1);
    }
  }
  for (const MatchOutcome outcome : kDrawingOrder) {
    for (const FeatureObservation& observation : observations) {
      if (observation.outcome == outcome && to_overlay.inside_image(observation.predicted)) {
        draw_observation(overlay, observation, to_overlay, options);
      }
    }
  }
  if (options.draw_legend) draw_legend(overlay, legend_entries(detections, observations, stats, options));
  return overlay;
}

bool display_available() {
  const char* display = std::getenv("DISPLAY");
  return display != nullptr && *display != '\0';
}

void OverlaySinkOptions::validate() const {
  if (!video.empty() && !positive_and_finite(video_fps)) {
    throw std::invalid_argument("overlay video fps must be positive and finite, got " + format_number(video_fps));
  }
}

std::string overlay_file_name(std::size_t frame) {
  std::ostringstream name;
  name << "frame_" << std::setw(6) << std::setfill('0') << frame << ".png";
  return name.str();
}

OverlaySink::OverlaySink(OverlaySinkOptions options) : options_(std::move(options)) {
  options_.validate();
  if (!options_.directory.empty()) io::create_directories(options_.directory, "overlay directory");
  if (options_.video.has_parent_path()) {
    io::create_directories(options_.video.parent_path(), "directory of the overlay video");
  }
  shows_window_ = options_.window && display_available();
  if (shows_window_) cv::namedWindow(kWindowName, cv::WINDOW_AUTOSIZE);
}

OverlaySink::~OverlaySink() {
  if (shows_window_) cv::destroyWindow(kWindowName);
}

void OverlaySink::write(std::size_t frame, const cv::Mat& overlay) {
  if (overlay.empty() || overlay.type() != CV_8UC3) {
    throw std::invalid_argument("the overlay of frame " + std::to_string(frame) +
                                " must be a BGR 8-bit image (CV_8UC3), got " +
                                (overlay.empty() ? std::string("an empty one") : cv::typeToString(overlay.type())));
  }
  if (!options_.directory.empty()) io::write_image(options_.directory / overlay_file_name(frame), overlay);
  if (!options_.video.empty()) append_to_video(frame, overlay);
  if (shows_window_) {
    cv::imshow(kWindowName, overlay);
    cv::waitKey(1);  // runs the GUI's event loop once: without it the window is never repainted
  }
}

void OverlaySink::append_to_video(std::size_t frame, const cv::Mat& overlay) {
  if (!video_.isOpened()) {
    if (!video_.open(options_.video.string(), kVideoCodec, options_.video_fps, overlay.size())) {
      throw std::runtime_error("cannot open overlay video " + options_.video.string() + " for writing (MJPG, " +
                               size_text(overlay.size()) + " at " + format_number(options_.video_fps) + " fps)");
    }
    video_frame_size_ = overlay.size();
  } else if (overlay.size() != video_frame_size_) {
    throw std::invalid_argument("the overlay of frame " + std::to_string(frame) + " is " +
                                size_text(overlay.size()) + " but the video " + options_.video.string() + " is " +
                                size_text(video_frame_size_));
  }
  video_.write(overlay);
}

}  // namespace kazeslam::viz
