// The detectors by name: each finds ranked keypoints on a textured image; unknown names are refused.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "kazeslam/slam/detector.hpp"

namespace kazeslam::slam {
namespace {

// Random grey rectangles and discs: corners for FAST, ORB and Harris, blobs for AKAZE.
cv::Mat shapes_image() {
  cv::Mat image(480, 640, CV_8U, cv::Scalar(90));
  cv::RNG rng(5);
  for (int i = 0; i < 60; ++i) {
    const cv::Point corner(rng.uniform(20, 600), rng.uniform(20, 440));
    const cv::Scalar grey(rng.uniform(0, 256));
    if (i % 2) {
      cv::rectangle(image, corner, corner + cv::Point(rng.uniform(10, 60), rng.uniform(10, 60)), grey, cv::FILLED);
    } else {
      cv::circle(image, corner, rng.uniform(4, 20), grey, cv::FILLED);
    }
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  return image;
}

TEST(Detectors, EachNameFindsRankedKeypoints) {
  const cv::Mat image = shapes_image();
  for (const std::string_view name : detector_names()) {
    const std::unique_ptr<Detector> detector = make_detector(name, {});
    EXPECT_EQ(detector->name(), name);
    const std::vector<cv::KeyPoint> keypoints = detector->detect(image);
    EXPECT_GT(keypoints.size(), 30u) << name;
    EXPECT_LE(keypoints.size(), 1000u) << name;
    float lowest = std::numeric_limits<float>::max(), highest = 0.0f;
    for (const cv::KeyPoint& k : keypoints) {
      EXPECT_TRUE(k.pt.x >= 0 && k.pt.y >= 0 && k.pt.x < image.cols && k.pt.y < image.rows) << name;
      lowest = std::min(lowest, k.response);
      highest = std::max(highest, k.response);
    }
    EXPECT_GT(highest, lowest) << name << ": responses must rank the keypoints";
  }
}

TEST(Detectors, CapKeepsTheStrongest) {
  const cv::Mat image = shapes_image();
  const std::vector<cv::KeyPoint> all = make_detector("fast", {})->detect(image);
  DetectorSettings capped;
  capped.max_keypoints = 20;
  const std::vector<cv::KeyPoint> strongest = make_detector("fast", capped)->detect(image);
  ASSERT_EQ(strongest.size(), 20u);
  std::vector<float> responses;
  for (const cv::KeyPoint& k : all) responses.push_back(k.response);
  std::sort(responses.rbegin(), responses.rend());
  for (const cv::KeyPoint& k : strongest) EXPECT_GE(k.response, responses[19]);
}

TEST(Detectors, UnknownNameIsRefusedWithTheList) {
  try {
    make_detector("sift");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("akaze, fast, orb, harris"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kazeslam::slam
