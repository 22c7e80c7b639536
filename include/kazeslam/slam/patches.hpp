// Active search by patches (Davison's MonoSLAM, Civera et al. 2010): a patch stored when a feature is
// initialised is warped by the homography of the plane through the feature (normal along its initial ray)
// from the pose of that time to the predicted pose, and the warped template is searched by zero-mean
// normalised cross-correlation inside the 95% gate of the prediction.
#pragma once

#include <optional>
#include <unordered_map>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "kazeslam/slam/camera.hpp"
#include "kazeslam/slam/matcher.hpp"

namespace kazeslam::slam {

struct PatchOptions {
  int stored_size = 41;           // px, odd: the patch kept from the initialising image
  int template_size = 13;         // px, odd: the warped template that is correlated
  double min_correlation = 0.8;   // ZNCC peak of an accepted match
  double min_template_std = 2.0;  // grey levels: flatter templates correlate with anything

  void validate() const;  // throws std::invalid_argument naming the option
};

struct StoredPatch {
  cv::Mat1f pixels;                                     // stored_size x stored_size, centred on `centre`
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();     // the initialising pixel
  CameraPose pose;                                      // of the initialising frame
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitZ();  // the initial ray, unit
};

StoredPatch store_patch(const cv::Mat& image, const Eigen::Vector2d& centre, const CameraPose& pose,
                        const Eigen::Vector3d& normal_world, int size);

// Where each pixel of the template around `predicted_pixel` seen from `current` falls in the stored patch
// (maps for cv::remap): a template pixel q is undistorted, taken through the plane homography into the
// initial view and distorted again, exactly at the template's corners, edge midpoints and centre and by
// the biquadratic through those nine in between; the offsets are applied from the stored centre, so the
// template stays centred on the initialising pixel whatever the error of the point estimate. Nothing
// when the warp leaves the stored patch or the geometry degenerates (plane through the camera, point
// behind a view).
struct TemplateWarp {
  cv::Mat1f x, y;  // template_size x template_size, stored-patch coordinates
};
std::optional<TemplateWarp> template_warp(const StoredPatch& patch, const Eigen::Vector4d& point_world,
                                         const CameraPose& current, const Eigen::Vector2d& predicted_pixel,
                                         const PinholeCamera& camera, int template_size);

// The template the feature should show there: the stored patch resampled through template_warp().
std::optional<cv::Mat1f> predict_template(const StoredPatch& patch, const Eigen::Vector4d& point_world,
                                          const CameraPose& current, const Eigen::Vector2d& predicted_pixel,
                                          const PinholeCamera& camera, int template_size);

struct CorrelationPeak {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // sub-pixel (parabola through the neighbours)
  double correlation = 0.0;
};

// The zero-mean normalised cross-correlation (cv::matchTemplate's TM_CCOEFF_NORMED) of the square
// `templ` at every position of `region` ((region.rows - templ.rows + 1) x (region.cols - templ.cols + 1)
// scores in [-1, 1]; 0 where the window is flat).
cv::Mat1f zncc_scores(const cv::Mat1f& region, const cv::Mat1f& templ);

// The best ZNCC position of `templ` (odd size, CV_32F) in the grey 8-bit `image` among the integer
// positions whose innovation from `centre` lies inside nu^T S^-1 nu < chi2; nothing when no position
// reaches `min_correlation`.
std::optional<CorrelationPeak> search_template(const cv::Mat& image, const cv::Mat1f& templ, const Eigen::Vector2d& centre,
                                               const Eigen::Matrix2d& s, double chi2, double min_correlation);

class PatchMatcher final : public FeatureMatcher {
 public:
  PatchMatcher(const PinholeCamera& camera, const PatchOptions& options = {});

  void add_feature(FeatureId id, const cv::KeyPoint& keypoint, const Eigen::Vector3d& ray_world, const CameraPose& pose,
                   const cv::Mat& image) override;
  void remove_feature(FeatureId id) override { patches_.erase(id); }
  void remove_all_features() override { patches_.clear(); }
  std::optional<Eigen::Vector2d> find(const SearchRequest& request, const CameraPose& pose,
                                      const cv::Mat& image) const override;

 private:
  PinholeCamera camera_;
  PatchOptions options_;
  std::unordered_map<FeatureId, StoredPatch> patches_;
};

}  // namespace kazeslam::slam
