// A detected keypoint in full-resolution pixel coordinates (the convention of OpenCV's KeyPoint::pt).
#pragma once

#include <vector>

namespace kazeslam::scalespace {

struct Keypoint {
  float x = 0.0f;
  float y = 0.0f;
  float size = 0.0f;      // diameter in full-resolution pixels: 2 * sigma * derivative_factor
  float response = 0.0f;  // scale-normalised Hessian determinant
  int octave = 0;
  int level = 0;          // index of the evolution level, 0 .. octaves*sublevels-1
};

using Keypoints = std::vector<Keypoint>;

}  // namespace kazeslam::scalespace
