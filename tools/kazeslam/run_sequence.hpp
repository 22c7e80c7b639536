// The tracker over a whole sequence, shared by `kazeslam run` and `kazeslam demo`.
#pragma once

#include <cstdint>
#include <string>

#include "kazeslam/slam/map_management.hpp"
#include "kazeslam/slam/ransac.hpp"

namespace kazeslam::cli {

struct RunArgs {
  std::string sequence;
  std::string calibration_yaml;
  std::string preset;
  std::string detector = "akaze";
  std::string backend = "cpu";
  int threads = 0;
  std::string trajectory_out;
  std::string stats_csv;
  std::string plot_png;
  bool json = false;
  bool pipelined = true;
  bool realtime = false;
  double playback_speed = 1.0;
  int frames_in_flight = 4;
  int max_frames = 0;  // 0: all
  std::uint64_t seed = slam::RansacOptions{}.seed;
  double ransac_threshold_px = slam::RansacOptions{}.inlier_threshold_px;
  int detection_margin = slam::MapOptions{}.detection_margin;
  int initialisation_surplus = slam::MapOptions{}.initialisation_surplus;
  int max_feature_age = slam::MapOptions{}.max_feature_age;
  bool progress = true;  // on a terminal
  std::string viz_dir;    // overlays of detections, matches and RANSAC outcomes per frame
  std::string viz_video;
  bool viz_window = false;
  std::string viz_frames;  // FrameSelection syntax; empty: every frame
};

// Runs the tracker over the sequence, writes the requested files and prints the summary (text or JSON),
// with the ATE when the sequence has ground truth.
void run_sequence(const RunArgs& args);

}  // namespace kazeslam::cli
