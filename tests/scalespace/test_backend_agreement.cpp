// Every fast backend against the reference backend on the same cases, level by level and keypoint by
// keypoint (tolerances in support/backend_agreement.hpp): a real photograph with the default options,
// every diffusivity on an odd-sized image (non-integer area halving), and a set of non-default options.
#include <gtest/gtest.h>

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "kazeslam/scalespace/detector.hpp"
#include "support/backend_agreement.hpp"
#include "support/opencl_available.hpp"
#include "support/test_data.hpp"
#include "support/test_images.hpp"

namespace kazeslam::scalespace {
namespace {

struct AgreementCase {
  BackendKind backend;
  OpenClSchedule schedule;  // for opencl
  std::string name;
  DetectorOptions options;
  std::function<cv::Mat()> image;
  std::size_t minimum_keypoints;
};

// "cpu", "opencl_bands", "opencl_images"
std::string backend_name(const AgreementCase& c) {
  std::string name(to_string(c.backend));
  if (c.backend == BackendKind::OpenCL) name.append("_").append(to_string(c.schedule));
  return name;
}

void PrintTo(const AgreementCase& c, std::ostream* os) { *os << backend_name(c) << "/" << c.name; }

std::vector<AgreementCase> agreement_cases() {
  std::vector<AgreementCase> cases;
  // Both OpenCL schedules on whatever device there is: each device kind runs one of them by default.
  const std::pair<BackendKind, OpenClSchedule> backends[] = {{BackendKind::Cpu, OpenClSchedule::Auto},
                                                             {BackendKind::OpenCL, OpenClSchedule::Bands},
                                                             {BackendKind::OpenCL, OpenClSchedule::WholeImage}};
  for (const auto& [backend, schedule] : backends) {
    cases.push_back({backend, schedule, "graf", {}, test::graf_640x480, 100});
    for (Diffusivity d : {Diffusivity::PeronaMalikG1, Diffusivity::PeronaMalikG2, Diffusivity::Weickert,
                          Diffusivity::Charbonnier}) {
      DetectorOptions options;
      options.diffusivity = d;
      options.border_margin = 0.0f;
      cases.push_back(
          {backend, schedule, std::string(to_string(d)), options, [] { return test::textured_image(331, 247); }, 10});
    }
    DetectorOptions other;
    other.octaves = 3;
    other.sublevels = 3;
    other.sigma0 = 2.0f;
    other.threshold = 0.0005f;
    other.derivative_factor = 1.2f;
    other.subpixel = false;
    other.border_margin = 2.0f;
    other.contrast_percentile = 0.5f;
    other.contrast_bins = 1000;
    cases.push_back({backend, schedule, "other_options", other, [] { return test::textured_image(256, 200); }, 1});
  }
  return cases;
}

class BackendAgreement : public ::testing::TestWithParam<AgreementCase> {};

TEST_P(BackendAgreement, MatchesReference) {
  const AgreementCase& c = GetParam();
  if (c.backend == BackendKind::OpenCL) KAZESLAM_SKIP_WITHOUT_OPENCL();
  const cv::Mat image = c.image();
  KAZESLAM_SKIP_IF_MISSING(image, test::opencv_samples_dir() / "graf1.png");
  OpenClOptions opencl;
  opencl.schedule = c.schedule;
  Detector fast(c.options, c.backend, 2, opencl);
  fast.keep_levels(true);
  Detector reference(c.options, BackendKind::Reference, 1);
  const Keypoints a = fast.detect(image);
  const Keypoints b = reference.detect(image);
  test::expect_levels_agree(fast, reference);
  test::expect_keypoints_agree(a, b);
  EXPECT_GE(b.size(), c.minimum_keypoints);
}

INSTANTIATE_TEST_SUITE_P(FastBackends, BackendAgreement, ::testing::ValuesIn(agreement_cases()),
                         [](const auto& test_info) {
                           return backend_name(test_info.param) + "_" + test_info.param.name;
                         });

// A grey 8-bit frame goes to the backend as it is and the backend scales it (the opencl backend on the
// device); any other input is scaled by to_unit_float first. Both must give the same levels and
// keypoints bit for bit, on every backend, in both OpenCL schedules and at a GPU's vector width.
TEST(EightBitInput, GivesTheResultsOfItsUnitFloats) {
  struct Backend {
    BackendKind kind;
    OpenClOptions opencl;
  };
  std::vector<Backend> backends = {{BackendKind::Reference, {}}, {BackendKind::Cpu, {}}};
  if (test::have_opencl()) {
    for (OpenClSchedule schedule : {OpenClSchedule::Bands, OpenClSchedule::WholeImage}) {
      for (int vector_width : {0, 4}) {
        OpenClOptions opencl;
        opencl.schedule = schedule;
        opencl.vector_width = vector_width;
        backends.push_back({BackendKind::OpenCL, opencl});
      }
    }
  }
  // 403 columns: the last vector of each row reaches beyond the width.
  const cv::Mat bytes = test::textured_image(403, 301);
  cv::Mat1f unit;
  to_unit_float(bytes, unit);
  for (const Backend& backend : backends) {
    Detector from_bytes({}, backend.kind, 2, backend.opencl);
    Detector from_floats({}, backend.kind, 2, backend.opencl);
    from_bytes.keep_levels(true);
    from_floats.keep_levels(true);
    SCOPED_TRACE(from_bytes.backend_description());
    const Keypoints a = from_bytes.detect(bytes);
    const Keypoints b = from_floats.detect(unit);
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(test::identical(a, b)) << a.size() << " keypoints from bytes, " << b.size() << " from floats";
    EXPECT_EQ(from_bytes.backend().contrast_factor(), from_floats.backend().contrast_factor());
    test::expect_identical_levels(from_bytes, from_floats);
  }
}

}  // namespace
}  // namespace kazeslam::scalespace
