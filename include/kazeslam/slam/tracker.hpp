// The EKF MonoSLAM tracker: one process() call per frame, in the order of reference.md section 2 (map
// management on the previous image, prediction, new image, predicted measurements and warped patches,
// matching, 1-point RANSAC, low-innovation update, rescue, high-innovation update), with per-frame
// statistics and the robustness rules for bad input (unusable or blank images, time jumps, lost tracks).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/feature_init.hpp"
#include "kazeslam/slam/map_management.hpp"
#include "kazeslam/slam/matcher.hpp"
#include "kazeslam/slam/measurement.hpp"
#include "kazeslam/slam/patches.hpp"
#include "kazeslam/slam/propagation.hpp"
#include "kazeslam/slam/ransac.hpp"
#include "kazeslam/slam/state.hpp"

namespace kazeslam::slam {

// Units: map length units (the monocular map's own, fixed by the inverse-depth prior), radians, pixels,
// and ticks of tick_seconds for time (reference.md: dt = 1 per frame).
struct TrackerOptions {
  ProcessNoise process_noise;          // per tick^2 (see propagation.hpp)
  double tick_seconds = 1.0 / 30.0;    // timestamps are divided by this; the reference's frame at 30 Hz
  double pixel_noise_std = 1.0;        // px: R = std^2 I
  double initial_velocity_std = 0.025;          // length units / tick
  double initial_angular_velocity_std = 0.025;  // rad / tick
  InverseDepthPrior inverse_depth_prior;
  double gate_chi2 = kChiSquare95TwoDof;  // the search region
  // Features whose S has an eigenvalue above max_search_eigenvalue * (fx / reference_focal_px)^2 px^2 are
  // not searched. The reference's 100 px^2 is for its 320x240 camera of about 194 px focal length; scaling
  // keeps the same angular limit for any camera (about 710 px^2 for TUM's 517 px). reference_focal_px = fx
  // turns the scaling off.
  double max_search_eigenvalue = 100.0;
  double reference_focal_px = 194.0;
  // When fewer features than this pass that limit (after a dropout every gate has grown past it), the ones
  // with the smallest S are searched anyway, so that the filter can recover; the reference would stay blind.
  int min_searched_features = 6;
  PatchOptions patches;
  RansacOptions ransac;
  MapOptions map;
  // Robustness. A frame with fewer inliers than min_inliers is untracked; after more than
  // max_untracked_frames consecutive untracked frames the track is lost and the map is re-initialised
  // (again every max_untracked_frames + 1 frames while it stays lost), keeping the last pose.
  int min_inliers = 3;
  int max_untracked_frames = 10;
  // A stamp gap above this many ticks makes the velocity unknown again (reset to its initial uncertainty).
  double max_time_gap_ticks = 10.0;
  // Images whose grey-level standard deviation is below this are blank (black, white, lens cap).
  double blank_image_max_std = 2.0;
  // Every this many frames the covariance gets the full PSD test (O(n^3)/3); the cheap one runs every frame.
  int covariance_check_interval = 30;

  void validate() const;  // throws std::invalid_argument naming the option
};

struct FrameIssues {
  bool bad_image = false;            // empty, not 8-bit, or not the calibration's size: not measured
  bool blank_image = false;          // no texture: not measured
  bool time_jump = false;            // stamp not after the last one, or a gap above max_time_gap_ticks
  bool no_features = false;          // the map was empty when the frame was measured
  bool few_inliers = false;          // features were there but fewer than min_inliers were inliers
  bool update_failed = false;        // an EKF update was refused (S not PD, non-finite increment)
  bool covariance_repaired = false;  // P failed a check and was projected onto the PSD cone
  bool reinitialised = false;        // the map was dropped and the filter restarted from the last pose

  bool any() const;
  std::string to_string() const;  // "bad_image|time_jump", or "" when none
};

// Milliseconds per stage of process().
struct StageTimes {
  double map_management = 0.0;
  double prediction = 0.0;
  double measurement_prediction = 0.0;  // predicted measurements, S and gates
  double matching = 0.0;                // warped patches and ZNCC search
  double ransac = 0.0;
  double low_innovation_update = 0.0;
  double rescue = 0.0;
  double high_innovation_update = 0.0;
  double total = 0.0;
};

struct FrameStats {
  std::size_t frame = 0;
  double timestamp = 0.0;
  double dt_ticks = 0.0;          // the prediction's time step (0 on the first frame)
  std::size_t features = 0;       // in the state at the end of the frame
  std::size_t inverse_depth_features = 0;
  std::size_t xyz_features = 0;
  Eigen::Index state_dimension = 0;
  std::size_t predicted = 0;      // projected into the image
  std::size_t searched = 0;       // of those, with S small enough to search
  std::size_t matched = 0;        // found inside the gate
  std::size_t low_innovation_inliers = 0;
  std::size_t rescued = 0;
  std::size_t added = 0;
  std::size_t deleted = 0;        // deleted or evicted
  std::size_t converted = 0;
  std::size_t hypotheses = 0;
  StageTimes times;
  FrameIssues issues;
  bool degraded = false;  // not lost, but untracked or with an issue
  bool lost = false;      // more than max_untracked_frames untracked frames in a row

  std::size_t inliers() const { return low_innovation_inliers + rescued; }
};

struct FrameResult {
  FrameStats stats;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // camera centre in the world (the first camera's frame)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world from camera
};

enum class MatchOutcome {
  NotSearched,          // S too large
  NotFound,             // the matcher found nothing
  OutsideGate,          // the matcher's answer failed the gate
  LowInnovationInlier,  // in the best RANSAC support
  Rescued,              // high-innovation inlier
  Rejected,             // outlier
};

// What happened to each feature predicted inside the image in the last frame.
struct FeatureObservation {
  FeatureId id = 0;
  Eigen::Vector2d predicted = Eigen::Vector2d::Zero();
  Eigen::Matrix2d innovation_covariance = Eigen::Matrix2d::Identity();
  std::optional<Eigen::Vector2d> measured;
  MatchOutcome outcome = MatchOutcome::NotSearched;
};

class Tracker {
 public:
  // The camera of `calibration` (PinholeCamera); without a matcher, active search by patches (PatchMatcher
  // with options.patches). Throws std::invalid_argument for invalid intrinsics or options.
  explicit Tracker(const io::Calibration& calibration, const TrackerOptions& options = {},
                   std::unique_ptr<FeatureMatcher> matcher = nullptr);

  // Whether the next image given to process() should be searched for keypoints (MapOptions::detection_margin).
  // It is decided before that frame is tracked, so that a pipeline can detect while the filter runs.
  bool wants_detections() const;

  // One frame: `image` grey or BGR 8-bit of the calibration's size, `timestamp` in seconds. Never throws for
  // bad input: the frame is reported degraded or lost instead, and the pose is always finite. Its patch
  // searches run in parallel in the caller's TBB arena. It allocates covariance-sized blocks (about 1 MB
  // with 60 features) several times a frame: with glibc, keep freed memory in the process as the kazeslam
  // CLI does (tools/kazeslam/main.cpp), or each block faults its pages in afresh (a quarter of the filter's
  // time on the fr1_room render).
  FrameResult process(const cv::Mat& image, double timestamp);
  // Keypoints of the image last given to process(), for new features at the next frame's map management;
  // must come before the next process(). Ignored when that image was unusable.
  void add_detections(std::span<const cv::KeyPoint> detections);
  // process() then add_detections(), for callers that detect before tracking.
  FrameResult process(const cv::Mat& image, double timestamp, std::span<const cv::KeyPoint> detections);

  const FilterState& state() const { return state_; }
  const PinholeCamera& camera() const { return camera_; }
  const TrackerOptions& options() const { return options_; }
  std::span<const FeatureObservation> last_observations() const { return observations_; }

 private:
  void manage_map(FrameStats& stats);
  void predict(double timestamp, FrameStats& stats);
  cv::Mat usable_grey(const cv::Mat& image, FrameIssues& issues) const;
  std::vector<Match> predict_and_match(const cv::Mat& grey, FrameStats& stats, std::vector<std::size_t>& observation_of_match);
  void update(std::span<const Match> matches, std::span<const std::size_t> observation_of_match, FrameStats& stats);
  void keep_covariance_healthy(FrameStats& stats);
  void reset_motion();
  void reinitialise();

  TrackerOptions options_;
  PinholeCamera camera_;
  std::unique_ptr<FeatureMatcher> matcher_;
  FilterState state_;
  std::mt19937_64 random_;
  std::uint64_t cycle_ = 0;  // EKF cycles (frames) so far
  std::optional<double> last_timestamp_;
  std::size_t last_inliers_ = 0;
  int untracked_frames_ = 0;
  cv::Mat previous_image_;  // grey, empty when the previous frame was unusable
  std::vector<cv::KeyPoint> previous_detections_;
  CameraVector last_good_camera_;
  std::vector<FeatureObservation> observations_;
  double search_eigenvalue_limit_;  // px^2, for this camera
};

}  // namespace kazeslam::slam
