// The pairs of work that the perf checks compare, each a candidate (kazeslam's code) and a baseline to
// run in turn: the timing checks (test_detect_ratios.cpp, test_filter_ratio.cpp) time them, the work
// checks (test_work_ratios.cpp) count their instructions, so that both gates measure the same calls.
#pragma once

#include <cstddef>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <tbb/task_arena.h>

#include "kazeslam/scalespace/detector.hpp"
#include "support/filter_world.hpp"

namespace kazeslam::test {

// OpenCV runs its parallel loops on a pool of its own: limited for the life of this object, then restored.
class OpenCvThreadLimit {
 public:
  explicit OpenCvThreadLimit(int threads) : previous_(cv::getNumThreads()) { cv::setNumThreads(threads); }
  ~OpenCvThreadLimit() { cv::setNumThreads(previous_); }
  OpenCvThreadLimit(const OpenCvThreadLimit&) = delete;
  OpenCvThreadLimit& operator=(const OpenCvThreadLimit&) = delete;

 private:
  int previous_;
};

// The cpu backend against OpenCV 4.6's AKAZE, both on one thread, detecting in the same image.
class CpuDetectAgainstOpenCvAkaze {
 public:
  explicit CpuDetectAgainstOpenCvAkaze(cv::Mat image) : image_(std::move(image)) {}
  void candidate() { cpu_.detect(image_); }
  void baseline() { akaze_->detect(image_, akaze_keypoints_); }

 private:
  cv::Mat image_;
  OpenCvThreadLimit one_opencv_thread_{1};
  scalespace::Detector cpu_{{}, scalespace::BackendKind::Cpu, 1};
  cv::Ptr<cv::AKAZE> akaze_ = cv::AKAZE::create();
  std::vector<cv::KeyPoint> akaze_keypoints_;
};

// The cpu backend against the reference backend, both on one thread, detecting in the same image.
class CpuDetectAgainstReference {
 public:
  explicit CpuDetectAgainstReference(cv::Mat image) : image_(std::move(image)) {}
  void candidate() { cpu_.detect(image_); }
  void baseline() { reference_.detect(image_); }

 private:
  cv::Mat image_;
  scalespace::Detector cpu_{{}, scalespace::BackendKind::Cpu, 1};
  scalespace::Detector reference_{{}, scalespace::BackendKind::Reference, 1};
};

// C += A B with fixed square matrices of doubles, through the same Eigen and compiler flags as the filter,
// whose covariance update is the same kind of dense product. The size makes it about as long as one filter
// frame, so that both sides meet the same noise.
class FixedMatrixProduct {
 public:
  static constexpr Eigen::Index kSize = 208;

  void run() { product_.noalias() += left_ * right_; }

 private:
  // Entries 1 / kSize: the product grows by 1 / kSize a call, far from overflow however long the test.
  Eigen::MatrixXd left_ = Eigen::MatrixXd::Constant(kSize, kSize, 1.0 / kSize);
  Eigen::MatrixXd right_ = left_;
  Eigen::MatrixXd product_ = Eigen::MatrixXd::Zero(kSize, kSize);
};

// One EKF frame, prediction and the whole 1-point RANSAC update with 50 inverse-depth features
// (bench_filter's BM_PredictRansacUpdate/50), against the fixed matrix product.
class FilterFrameAgainstFixedMatrixProduct {
 public:
  // On one thread, as the matrix product: the covariance update's parallel loops would add the TBB
  // workers' hand-offs to the CPU time (1.03-1.08x measured with two threads), a cost of the schedule
  // rather than of the filter's code.
  void candidate() {
    one_thread_.execute([&] { predict_and_ransac_update(world_, camera_, ++frame_, random_); });
  }
  void baseline() { product_.run(); }

 private:
  slam::PinholeCamera camera_ = freiburg1_camera();
  FilterWorld world_ = make_filter_world(50, false, camera_);
  std::mt19937_64 random_{2};
  std::size_t frame_ = 0;
  FixedMatrixProduct product_;
  tbb::task_arena one_thread_{1};
};

}  // namespace kazeslam::test
