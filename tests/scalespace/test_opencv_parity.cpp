// The reference backend against OpenCV 4.6 cv::AKAZE with the same options on real photographs:
// at least 95% of OpenCV's keypoints within 1 px, and counts within 5% (docs/parity.md explains the rest).
#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>

#include "kazeslam/scalespace/detector.hpp"
#include "support/keypoint_matching.hpp"
#include "support/test_data.hpp"

namespace kazeslam {
namespace {

using scalespace::BackendKind;
using scalespace::Detector;

struct ParityCase {
  std::string name;
  std::filesystem::path path;
};

std::vector<ParityCase> parity_cases() {
  std::vector<ParityCase> cases{{"opencv_graf1", test::opencv_samples_dir() / "graf1.png"},
                                {"opencv_graf3", test::opencv_samples_dir() / "graf3.png"}};
  for (const char* sequence : {"bark", "bikes", "boat", "graf", "leuven", "trees", "ubc", "wall"}) {
    cases.push_back({std::string("oxford_") + sequence + "_img1",
                     test::shared_dir() / "data" / "oxford" / sequence / "img1.png"});
  }
  return cases;
}

class OpenCvParity : public ::testing::TestWithParam<ParityCase> {};

TEST_P(OpenCvParity, ReferenceMatchesOpenCvAkaze) {
  const cv::Mat image = test::load_grey(GetParam().path);
  KAZESLAM_SKIP_IF_MISSING(image, GetParam().path);

  std::vector<cv::KeyPoint> expected;
  cv::AKAZE::create()->detect(image, expected);

  Detector detector({}, BackendKind::Reference, 1);
  const scalespace::Keypoints found = detector.detect(image);

  const double recall = test::fraction_found(test::points_of(expected), test::points_of(found), 1.0f, false);
  EXPECT_GE(recall, 0.95) << "OpenCV found " << expected.size() << ", reference " << found.size();
  EXPECT_LE(test::relative_difference(found.size(), expected.size()), 0.05)
      << "OpenCV found " << expected.size() << ", reference " << found.size();
  RecordProperty("opencv_keypoints", static_cast<int>(expected.size()));
  RecordProperty("reference_keypoints", static_cast<int>(found.size()));
  RecordProperty("recall_percent", static_cast<int>(recall * 100.0));
  std::cout << GetParam().name << ": opencv " << expected.size() << ", reference " << found.size()
            << ", opencv keypoints within 1 px " << recall * 100.0 << "%\n";
}

INSTANTIATE_TEST_SUITE_P(RealImages, OpenCvParity, ::testing::ValuesIn(parity_cases()),
                         [](const auto& test_info) { return test_info.param.name; });

}  // namespace
}  // namespace kazeslam
