// The per-frame loop of EKF MonoSLAM and its robustness rules.
#include "kazeslam/slam/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "elapsed.hpp"
#include "kazeslam/slam/inverse_depth.hpp"

namespace kazeslam::slam {

namespace cb = camera_block;

namespace {

bool finite_positive(double value) { return std::isfinite(value) && value > 0.0; }

double largest_eigenvalue(const Eigen::Matrix2d& s) {
  const double half_trace = 0.5 * (s(0, 0) + s(1, 1));
  const double half_difference = 0.5 * (s(0, 0) - s(1, 1));
  return half_trace + std::sqrt(half_difference * half_difference + s(0, 1) * s(1, 0));
}

}  // namespace

void TrackerOptions::validate() const {
  process_noise.validate();
  inverse_depth_prior.validate();
  patches.validate();
  ransac.validate();
  map.validate();
  const std::pair<const char*, double> positive[] = {
      {"tick_seconds", tick_seconds},       {"pixel_noise_std", pixel_noise_std},
      {"initial_velocity_std", initial_velocity_std}, {"initial_angular_velocity_std", initial_angular_velocity_std},
      {"gate_chi2", gate_chi2},             {"max_search_eigenvalue", max_search_eigenvalue},
      {"reference_focal_px", reference_focal_px},
      {"max_time_gap_ticks", max_time_gap_ticks}};
  for (const auto& [name, value] : positive) {
    if (!finite_positive(value)) throw std::invalid_argument(std::string("tracker option ") + name + " must be finite and positive");
  }
  if (!(blank_image_max_std >= 0.0)) throw std::invalid_argument("tracker option blank_image_max_std must not be negative");
  if (min_inliers < 1) throw std::invalid_argument("tracker option min_inliers must be at least 1");
  if (min_searched_features < 0) throw std::invalid_argument("tracker option min_searched_features must not be negative");
  if (max_untracked_frames < 0) throw std::invalid_argument("tracker option max_untracked_frames must not be negative");
  if (covariance_check_interval < 1) throw std::invalid_argument("tracker option covariance_check_interval must be at least 1");
}

bool FrameIssues::any() const {
  return bad_image || blank_image || time_jump || no_features || few_inliers || update_failed || covariance_repaired ||
         reinitialised;
}

std::string FrameIssues::to_string() const {
  const std::pair<bool, const char*> flags[] = {
      {bad_image, "bad_image"},       {blank_image, "blank_image"},     {time_jump, "time_jump"},
      {no_features, "no_features"},   {few_inliers, "few_inliers"},     {update_failed, "update_failed"},
      {covariance_repaired, "covariance_repaired"}, {reinitialised, "reinitialised"}};
  std::string out;
  for (const auto& [set, name] : flags) {
    if (!set) continue;
    if (!out.empty()) out += '|';
    out += name;
  }
  return out;
}

Tracker::Tracker(const io::Calibration& calibration, const TrackerOptions& options, std::unique_ptr<FeatureMatcher> matcher)
    : options_(options), camera_(calibration), matcher_(std::move(matcher)), random_(options.ransac.seed) {
  options_.validate();
  const double focal_ratio = calibration.fx / options_.reference_focal_px;
  search_eigenvalue_limit_ = options_.max_search_eigenvalue * focal_ratio * focal_ratio;
  if (!matcher_) matcher_ = std::make_unique<PatchMatcher>(camera_, options_.patches);
  reinitialise();
  last_good_camera_ = state_.camera();
}

bool Tracker::wants_detections() const {
  return last_inliers_ < static_cast<std::size_t>(options_.map.target_measured_features + options_.map.detection_margin);
}

void Tracker::add_detections(std::span<const cv::KeyPoint> detections) {
  if (!previous_image_.empty()) previous_detections_.assign(detections.begin(), detections.end());
}

FrameResult Tracker::process(const cv::Mat& image, double timestamp, std::span<const cv::KeyPoint> detections) {
  FrameResult result = process(image, timestamp);
  add_detections(detections);
  return result;
}

FrameResult Tracker::process(const cv::Mat& image, double timestamp) {
  const Elapsed total;
  FrameStats stats;
  stats.frame = static_cast<std::size_t>(cycle_++);  // cycle_ counts from 1 while the frame is processed
  stats.timestamp = timestamp;
  observations_.clear();

  const Elapsed map_time;
  manage_map(stats);
  stats.times.map_management = map_time.ms();

  const Elapsed prediction_time;
  predict(timestamp, stats);
  stats.times.prediction = prediction_time.ms();

  const cv::Mat grey = usable_grey(image, stats.issues);
  std::vector<std::size_t> observation_of_match;
  const std::vector<Match> matches = grey.empty() ? std::vector<Match>{} : predict_and_match(grey, stats, observation_of_match);
  if (!grey.empty() && state_.feature_count() == 0) stats.issues.no_features = true;
  update(matches, observation_of_match, stats);
  keep_covariance_healthy(stats);

  last_inliers_ = stats.inliers();
  const bool tracked = stats.inliers() >= static_cast<std::size_t>(options_.min_inliers);
  if (!tracked && state_.feature_count() > 0 && !grey.empty()) stats.issues.few_inliers = true;
  untracked_frames_ = tracked ? 0 : untracked_frames_ + 1;
  stats.lost = untracked_frames_ > options_.max_untracked_frames;
  if (stats.lost && untracked_frames_ % (options_.max_untracked_frames + 1) == 0 && state_.feature_count() > 0) {
    reinitialise();
    stats.issues.reinitialised = true;
  }
  stats.degraded = !stats.lost && (!tracked || stats.issues.any());

  previous_detections_.clear();  // until add_detections() brings this image's
  if (grey.empty()) {
    previous_image_.release();
  } else {
    previous_image_ = grey.clone();  // the caller may reuse its buffer
  }
  last_good_camera_ = state_.camera();

  stats.features = state_.feature_count();
  for (const FeatureSlot& slot : state_.features()) {
    ++(slot.kind == FeatureKind::InverseDepth ? stats.inverse_depth_features : stats.xyz_features);
  }
  stats.state_dimension = state_.dimension();
  stats.times.total = total.ms();

  FrameResult result;
  result.stats = stats;
  result.position = state_.position();
  result.orientation = to_eigen(state_.orientation()).normalized();
  return result;
}

void Tracker::manage_map(FrameStats& stats) {
  const std::vector<FeatureId> doomed = features_to_delete(state_, options_.map, cycle_);
  state_.remove_features(doomed);
  for (const FeatureId id : doomed) matcher_->remove_feature(id);
  stats.deleted += doomed.size();

  const std::vector<FeatureId> linear = features_to_convert(state_, options_.map);
  for (const FeatureId id : linear) convert_to_xyz(state_, id);
  stats.converted = linear.size();

  const auto target = static_cast<std::size_t>(options_.map.target_measured_features);
  if (previous_image_.empty() || last_inliers_ >= target) return;
  std::vector<Eigen::Vector2d> predicted;
  for (const FeatureSlot& slot : state_.features()) {
    const std::optional<Eigen::Vector2d> pixel = predict_pixel(state_.mean(), slot, camera_);
    if (pixel && camera_.in_image(*pixel)) predicted.push_back(*pixel);
  }
  const std::size_t wanted = target + static_cast<std::size_t>(options_.map.initialisation_surplus) - last_inliers_;
  std::vector<std::size_t> chosen =
      choose_new_features(previous_detections_, predicted, camera_.width(), camera_.height(), wanted, options_.map);
  const std::vector<FeatureId> evicted = features_to_evict(state_, options_.map, chosen.size());
  state_.remove_features(evicted);
  for (const FeatureId id : evicted) matcher_->remove_feature(id);
  stats.deleted += evicted.size();
  const std::size_t room = static_cast<std::size_t>(options_.map.max_features) - state_.feature_count();
  chosen.resize(std::min(chosen.size(), room));

  const CameraPose pose = camera_pose(state_);
  const double pixel_variance = options_.pixel_noise_std * options_.pixel_noise_std;
  std::vector<Eigen::Vector2d> pixels;
  for (const std::size_t index : chosen) {
    pixels.emplace_back(previous_detections_[index].pt.x, previous_detections_[index].pt.y);
  }
  const std::vector<std::optional<FeatureId>> ids =
      add_inverse_depth_features(state_, pixels, camera_, options_.inverse_depth_prior, pixel_variance, cycle_);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const cv::KeyPoint& keypoint = previous_detections_[chosen[i]];
    const std::optional<FeatureId>& id = ids[i];
    if (!id) continue;
    const FeatureSlot& slot = *state_.find(*id);
    const Eigen::Vector3d ray = inverse_depth_ray(state_.mean()[slot.offset + 3], state_.mean()[slot.offset + 4]);
    matcher_->add_feature(*id, keypoint, ray, pose, previous_image_);
    ++stats.added;
  }
}

void Tracker::predict(double timestamp, FrameStats& stats) {
  if (!last_timestamp_) {
    if (std::isfinite(timestamp)) last_timestamp_ = timestamp;
    return;  // the first frame defines the origin; nothing to predict
  }
  double dt = (timestamp - *last_timestamp_) / options_.tick_seconds;
  if (!(std::isfinite(dt) && dt > 0.0)) {
    stats.issues.time_jump = true;
    dt = 1.0;
  } else if (dt > options_.max_time_gap_ticks) {
    // The constant-velocity guess over a long gap means nothing: forget the motion, step one tick.
    stats.issues.time_jump = true;
    reset_motion();
    dt = 1.0;
  }
  last_timestamp_ = std::isfinite(timestamp) ? timestamp : *last_timestamp_ + dt * options_.tick_seconds;
  stats.dt_ticks = dt;
  propagate(state_, dt, options_.process_noise);
}

cv::Mat Tracker::usable_grey(const cv::Mat& image, FrameIssues& issues) const {
  const int channels = image.channels();
  if (image.empty() || image.depth() != CV_8U || (channels != 1 && channels != 3 && channels != 4) ||
      image.cols != camera_.width() || image.rows != camera_.height()) {
    issues.bad_image = true;
    return {};
  }
  cv::Mat grey = image;
  if (channels == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  if (channels == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  cv::Scalar mean, std_dev;
  cv::meanStdDev(grey, mean, std_dev);
  if (std_dev[0] < options_.blank_image_max_std) {
    issues.blank_image = true;
    return {};
  }
  return grey;
}

std::vector<Match> Tracker::predict_and_match(const cv::Mat& grey, FrameStats& stats,
                                              std::vector<std::size_t>& observation_of_match) {
  const double pixel_variance = options_.pixel_noise_std * options_.pixel_noise_std;
  const CameraPose pose = camera_pose(state_);
  std::vector<MeasurementPrediction> searchable, too_uncertain;
  const Elapsed prediction_time;
  for (FeatureSlot& slot : state_.features()) {
    slot.counts.predicted_in_last_frame = false;
    const std::optional<MeasurementPrediction> prediction = predict_measurement(state_, slot, camera_, pixel_variance);
    if (!prediction || !camera_.in_image(prediction->pixel)) continue;
    slot.counts.predicted_in_last_frame = true;
    ++slot.counts.predicted;
    ++stats.predicted;
    FeatureObservation observation;
    observation.id = slot.id;
    observation.predicted = prediction->pixel;
    observation.innovation_covariance = prediction->innovation_covariance;
    observations_.push_back(observation);
    (largest_eigenvalue(prediction->innovation_covariance) < search_eigenvalue_limit_ ? searchable : too_uncertain)
        .push_back(*prediction);
  }
  const auto wanted = static_cast<std::size_t>(options_.min_searched_features);
  if (searchable.size() < wanted && !too_uncertain.empty()) {
    const std::size_t extra = std::min(wanted - searchable.size(), too_uncertain.size());
    const auto by_size = [](const MeasurementPrediction& a, const MeasurementPrediction& b) {
      return largest_eigenvalue(a.innovation_covariance) < largest_eigenvalue(b.innovation_covariance);
    };
    std::partial_sort(too_uncertain.begin(), too_uncertain.begin() + static_cast<std::ptrdiff_t>(extra), too_uncertain.end(), by_size);
    searchable.insert(searchable.end(), too_uncertain.begin(), too_uncertain.begin() + static_cast<std::ptrdiff_t>(extra));
    // Observations are in state order; the search below walks them in that order.
    std::sort(searchable.begin(), searchable.end(),
              [](const MeasurementPrediction& a, const MeasurementPrediction& b) { return a.id < b.id; });
  }
  stats.times.measurement_prediction = prediction_time.ms();

  const Elapsed matching_time;
  std::vector<SearchRequest> requests(searchable.size());
  for (std::size_t i = 0; i < searchable.size(); ++i) {
    SearchRequest& request = requests[i];
    request.id = searchable[i].id;
    request.predicted_pixel = searchable[i].pixel;
    request.innovation_covariance = searchable[i].innovation_covariance;
    request.gate_chi2 = options_.gate_chi2;
    request.point_world = homogeneous_world_point(state_.mean(), *state_.find(request.id));
  }
  // The searches are independent (10-40 us each): spread over the cores, isolated so that this thread
  // takes no other work (a detection beside the filter) while it waits for them.
  std::vector<std::optional<Eigen::Vector2d>> found(requests.size());
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(std::size_t{0}, requests.size(),
                      [&](std::size_t i) { found[i] = matcher_->find(requests[i], pose, grey); });
  });

  std::vector<Match> matches;
  std::size_t observation_index = 0;
  for (std::size_t i = 0; i < searchable.size(); ++i) {
    const MeasurementPrediction& prediction = searchable[i];
    while (observations_[observation_index].id != prediction.id) ++observation_index;
    FeatureObservation& observation = observations_[observation_index];
    ++stats.searched;
    observation.measured = found[i];
    if (!observation.measured) {
      observation.outcome = MatchOutcome::NotFound;
      continue;
    }
    const Match match{prediction, *observation.measured};
    if (!(squared_mahalanobis(prediction.innovation_covariance, match.innovation()) < options_.gate_chi2)) {
      observation.outcome = MatchOutcome::OutsideGate;
      continue;
    }
    observation.outcome = MatchOutcome::Rejected;  // until RANSAC says otherwise
    matches.push_back(match);
    observation_of_match.push_back(observation_index);
  }
  stats.matched = matches.size();
  stats.times.matching = matching_time.ms();
  return matches;
}

void Tracker::update(std::span<const Match> matches, std::span<const std::size_t> observation_of_match, FrameStats& stats) {
  if (matches.empty()) return;
  const double pixel_variance = options_.pixel_noise_std * options_.pixel_noise_std;
  const RansacOutcome outcome = one_point_ransac_update(state_, matches, camera_, pixel_variance, options_.ransac, random_);
  stats.hypotheses = outcome.hypotheses;
  stats.times.ransac = outcome.ransac_ms;
  stats.times.low_innovation_update = outcome.low_update_ms;
  stats.times.rescue = outcome.rescue_ms;
  stats.times.high_innovation_update = outcome.high_update_ms;
  stats.issues.update_failed = outcome.low_update_failed || outcome.high_update_failed;
  const auto count_inliers = [&](std::span<const std::size_t> inliers, MatchOutcome kind, bool applied) {
    if (!applied) return std::size_t{0};
    for (const std::size_t i : inliers) {
      observations_[observation_of_match[i]].outcome = kind;
      FeatureSlot* slot = state_.find(matches[i].prediction.id);
      ++slot->counts.measured;
      slot->counts.last_measured_cycle = cycle_;
    }
    return inliers.size();
  };
  stats.low_innovation_inliers =
      count_inliers(outcome.low_innovation_inliers, MatchOutcome::LowInnovationInlier, !outcome.low_update_failed);
  stats.rescued = count_inliers(outcome.rescued, MatchOutcome::Rescued, !outcome.high_update_failed);
}

void Tracker::keep_covariance_healthy(FrameStats& stats) {
  auto p = state_.covariance();
  const bool full = cycle_ % static_cast<std::uint64_t>(options_.covariance_check_interval) == 0;
  const CovarianceHealth health = check_covariance(p, full);
  if (health.ok() && state_.mean().allFinite()) return;
  if (state_.mean().allFinite() && repair_covariance(p)) {
    stats.issues.covariance_repaired = true;
    return;
  }
  // Nothing to repair from: restart from the last finite camera.
  state_.mean().head<cb::size>() = last_good_camera_;
  reinitialise();
  stats.issues.update_failed = true;
  stats.issues.reinitialised = true;
}

void Tracker::reset_motion() {
  auto p = state_.covariance();
  const Eigen::Index motion = cb::velocity;
  const Eigen::Index motion_size = cb::size - cb::velocity;  // v and w
  state_.mean().segment(motion, motion_size).setZero();
  p.middleRows(motion, motion_size).setZero();
  p.middleCols(motion, motion_size).setZero();
  const double v_var = options_.initial_velocity_std * options_.initial_velocity_std;
  const double w_var = options_.initial_angular_velocity_std * options_.initial_angular_velocity_std;
  p.diagonal().segment<3>(cb::velocity).setConstant(v_var);
  p.diagonal().segment<3>(cb::angular_velocity).setConstant(w_var);
}

void Tracker::reinitialise() {
  state_.remove_all_features();
  matcher_->remove_all_features();
  // The pose is kept and becomes the new gauge: certain by definition, like the first one.
  state_.covariance().setZero();
  reset_motion();
  last_inliers_ = 0;
}

}  // namespace kazeslam::slam
