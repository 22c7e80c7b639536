// Detector repeatability under a known homography, the protocol of Mikolajczyk et al., "A comparison of
// affine region detectors", IJCV 2005 (../shared/docs/reference.md section 4; docs/repeatability.md).
#pragma once

#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

namespace kazeslam::eval {

// The elliptical region {centre + shape * u : |u| <= 1}. A circle of radius r has shape r * I; the image of a
// region under an affine map x -> A x + b is the region with centre A centre + b and shape A * shape.
struct Ellipse {
  cv::Point2d centre;
  cv::Matx22d shape;
};

// 1 - area(a ∩ b) / area(a ∪ b): 0 for identical regions, 1 for disjoint ones. Throws std::invalid_argument
// when a region is degenerate (zero area) or not finite.
double overlap_error(const Ellipse& a, const Ellipse& b);

// Reads an Oxford homography file (three rows of three whitespace-separated numbers, image 1 -> image n).
// Throws std::runtime_error naming the file when it is missing or unreadable, has fewer or more than 9
// numbers, holds a token that is not a number, a NaN or infinity, or the matrix is singular.
cv::Matx33d read_homography(const std::filesystem::path& path);

struct RepeatabilityOptions {
  // A pair of regions corresponds when its overlap error is below this (the protocol's 40%); at most 0.5,
  // which lets the search consider only pairs whose centres lie inside each other's region.
  double max_overlap_error = 0.4;
  // Both regions of a pair are scaled by the factor that gives the region of image 1 this radius; their
  // centres are not moved, so the tolerated offset is in pixels of image 1 whatever the keypoint's scale.
  double normalised_radius = 30.0;
};

struct RepeatabilityResult {
  int n1 = 0;               // keypoints of image 1 whose region lies in the part of the scene both images see
  int n2 = 0;               // the same for image 2
  int correspondences = 0;  // one-to-one pairs with overlap error below the threshold
  double repeatability = 0.0;  // correspondences / min(n1, n2); 0 when either count is 0
};

// Repeatability of keypoints1 (detected in an image of size1) against keypoints2 (in an image of size2), where
// `homography` maps image 1 to image 2 in pixel coordinates (OpenCV's convention, origin at the centre of the
// top-left pixel, as the Oxford files). A keypoint's region is the circle of radius size / 2 about pt; it is
// mapped into the other image through the affine approximation of the homography at its centre. Throws
// std::invalid_argument for a keypoint with a non-positive or non-finite size or position, an empty image size,
// a homography that is singular or not finite, or options out of range.
RepeatabilityResult repeatability(const std::vector<cv::KeyPoint>& keypoints1,
                                  const std::vector<cv::KeyPoint>& keypoints2, const cv::Matx33d& homography,
                                  cv::Size size1, cv::Size size2, const RepeatabilityOptions& options = {});

}  // namespace kazeslam::eval
