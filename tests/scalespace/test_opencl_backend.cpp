// The opencl backend's own cases against the reference backend (kernels wider than the image), its
// determinism, its program cache and its errors (the shared agreement cases are in
// test_backend_agreement.cpp). Without an OpenCL platform these tests skip; the
// naming and auto-selection tests run everywhere.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <unistd.h>

#include "kazeslam/scalespace/detector.hpp"
#include "kazeslam/scalespace/plan.hpp"
#include "scalespace/opencl_context.hpp"
#include "scalespace/opencl_kernel_sources.hpp"
#include "support/backend_agreement.hpp"
#include "support/exception_message.hpp"
#include "support/opencl_available.hpp"
#include "support/scoped_environment.hpp"
#include "support/test_data.hpp"
#include "support/test_images.hpp"

namespace kazeslam::scalespace {
namespace {

using test::expect_keypoints_agree;
using test::expect_levels_agree;
using test::identical;


// A fresh directory under the test temporary directory.
std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / (name + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Both schedules, whatever the device: each kind of device runs one of them by default.
constexpr OpenClSchedule kSchedules[] = {OpenClSchedule::Bands, OpenClSchedule::WholeImage};

OpenClOptions with_schedule(OpenClSchedule schedule) {
  OpenClOptions options;
  options.schedule = schedule;
  return options;
}

// Kernels wider than a vector of pixels and than the level itself take the lane-by-lane border path.
TEST(OpenClBackend, KernelsWiderThanTheImageMatchReference) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  DetectorOptions options;
  options.octaves = 2;
  options.sigma0 = 4.0f;
  options.derivative_factor = 6.0f;
  options.border_margin = 0.0f;
  for (const OpenClSchedule schedule : kSchedules) {
    for (const cv::Size size : {cv::Size(61, 45), cv::Size(23, 17)}) {
      SCOPED_TRACE(std::string(to_string(schedule)) + " " + std::to_string(size.width) + "x" +
                   std::to_string(size.height));
      const cv::Mat image = test::textured_image(size.width, size.height);
      Detector opencl(options, BackendKind::OpenCL, 1, with_schedule(schedule));
      Detector reference(options, BackendKind::Reference, 1);
      const Keypoints a = opencl.detect(image);
      const Keypoints b = reference.detect(image);
      expect_levels_agree(opencl, reference);
      expect_keypoints_agree(a, b);
    }
  }
}

// The schedules compute the same arithmetic in the same order: the same keypoints bit for bit, and
// the same level images.
// Bit for bit, level by level. 403x301 leaves partial FED tiles (fed_steps_in_tiles) at the right and
// bottom of the large levels, and partial bands.
TEST(OpenClBackend, TheTwoSchedulesGiveTheSameResults) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(403, 301)}) {
    SCOPED_TRACE(testing::Message() << size.width << "x" << size.height);
    const cv::Mat image = test::textured_image(size.width, size.height);
    Detector bands({}, BackendKind::OpenCL, 1, with_schedule(OpenClSchedule::Bands));
    Detector images({}, BackendKind::OpenCL, 1, with_schedule(OpenClSchedule::WholeImage));
    const Keypoints a = bands.detect(image);
    const Keypoints b = images.detect(image);
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(identical(a, b)) << a.size() << " keypoints in bands, " << b.size() << " in whole-image passes";
    test::expect_identical_levels(bands, images);
  }
}

// Each lane computes its own pixel, so the vector width changes nothing: the same keypoints and level
// images at 4 (a GPU's width), 8 and 16 pixels per work-item, in both schedules. This runs a GPU's
// kernel configuration (4 lanes, whole-image passes) on whatever device the tests have.
TEST(OpenClBackend, EveryVectorWidthGivesTheSameResults) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  const cv::Mat image = test::textured_image(331, 247);
  Detector reference({}, BackendKind::Reference, 1);
  const Keypoints expected = reference.detect(image);
  ASSERT_GE(expected.size(), 50u);
  std::optional<Detector> first;  // the first configuration's, which every other must equal bit for bit
  Keypoints first_keypoints;
  for (const OpenClSchedule schedule : kSchedules) {
    for (const int width : {4, 8, 16}) {
      SCOPED_TRACE(std::string(to_string(schedule)) + ", vector width " + std::to_string(width));
      OpenClOptions options = with_schedule(schedule);
      options.vector_width = width;
      std::optional<Detector> later;
      Detector& opencl = (first ? later : first).emplace(DetectorOptions{}, BackendKind::OpenCL, 1, options);
      const Keypoints keypoints = opencl.detect(image);
      expect_keypoints_agree(keypoints, expected);
      if (!later) {
        first_keypoints = keypoints;
        continue;
      }
      EXPECT_TRUE(identical(keypoints, first_keypoints));
      test::expect_identical_levels(opencl, *first);
    }
  }
}

TEST(OpenClBackend, AnUnsupportedVectorWidthGivesAClearError) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  OpenClOptions options;
  options.vector_width = 6;
  const std::string message =
      test::message_of<std::invalid_argument>([&] { Detector({}, BackendKind::OpenCL, 1, options); });
  EXPECT_EQ(message, "OpenCL vector width 6 (expected 0, 4, 8 or 16)");
}

TEST(OpenClBackend, RepeatedAndResizedDetectionsAreIdentical) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  const cv::Mat large = test::textured_image(640, 480);
  const cv::Mat small = test::textured_image(320, 240);
  Detector detector({}, BackendKind::OpenCL, 2);
  const Keypoints first = detector.detect(large);
  EXPECT_FALSE(first.empty());
  EXPECT_TRUE(identical(first, detector.detect(large)));
  const Keypoints small_first = detector.detect(small);
  EXPECT_TRUE(identical(first, detector.detect(large)));
  Detector fresh({}, BackendKind::OpenCL, 2);
  EXPECT_TRUE(identical(small_first, fresh.detect(small)));
}

TEST(OpenClBackend, TwoDetectorsSharingADeviceAgree) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  EXPECT_EQ(opencl::DeviceContext::acquire({}), opencl::DeviceContext::acquire({}));
  const cv::Mat image = test::textured_image(400, 300);
  const cv::Mat other = test::textured_image(400, 300, 11);
  Detector one({}, BackendKind::OpenCL, 1);
  Detector two({}, BackendKind::OpenCL, 1);
  const Keypoints a = one.detect(image);
  two.detect(other);  // the detectors keep their own buffers and queues
  const Keypoints b = two.detect(image);
  EXPECT_TRUE(identical(a, b));
  for (std::size_t i = 0; i < one.plan()->level_count(); ++i) {
    EXPECT_EQ(cv::norm(one.backend().level(i).evolved, two.backend().level(i).evolved, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(one.backend().level(i).response, two.backend().level(i).response, cv::NORM_INF), 0.0);
  }
}

TEST(OpenClBackend, TinyAndFlatImagesGiveNoKeypoints) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  for (const OpenClSchedule schedule : kSchedules) {
    SCOPED_TRACE(to_string(schedule));
    Detector detector({}, BackendKind::OpenCL, 1, with_schedule(schedule));
    for (int size : {1, 2, 3, 7}) {
      cv::Mat1b image(size, size);
      cv::randu(image, 0, 255);
      EXPECT_TRUE(detector.detect(image).empty()) << size << "x" << size;
    }
    EXPECT_TRUE(detector.detect(cv::Mat1b(64, 96, uchar{128})).empty());
    EXPECT_FLOAT_EQ(detector.backend().contrast_factor(), 0.03f);

    DetectorOptions no_border;
    no_border.border_margin = 0.0f;
    Detector opencl(no_border, BackendKind::OpenCL, 1, with_schedule(schedule));
    Detector reference(no_border, BackendKind::Reference, 1);
    cv::Mat1b image(7, 9, uchar{0});
    image(3, 4) = 255;
    expect_keypoints_agree(opencl.detect(image), reference.detect(image));
    expect_levels_agree(opencl, reference);
  }
}

TEST(OpenClBackend, StageTimesComeFromTheDevice) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  for (const OpenClSchedule schedule : kSchedules) {
    SCOPED_TRACE(to_string(schedule));
    Detector detector({}, BackendKind::OpenCL, 1, with_schedule(schedule));
    detector.detect(test::textured_image(320, 240));
    const StageTimes& t = detector.last_times();
    EXPECT_GT(t.contrast, 0.0);
    EXPECT_GT(t.smoothing, 0.0);
    // In bands the FED's wavefront computes the conductivities, which count as diffusion.
    if (schedule == OpenClSchedule::Bands) {
      EXPECT_EQ(t.conductivity, 0.0);
    } else {
      EXPECT_GT(t.conductivity, 0.0);
    }
    EXPECT_GT(t.diffusion, 0.0);
    EXPECT_GT(t.hessian, 0.0);
    EXPECT_GT(t.candidates, 0.0);
    EXPECT_EQ(detector.backend_kind(), BackendKind::OpenCL);
    EXPECT_EQ(detector.backend_description().rfind("opencl on ", 0), 0u) << detector.backend_description();
  }
}

TEST(OpenClBackend, AnUnknownScheduleGivesAClearError) {
  EXPECT_EQ(parse_opencl_schedule("bands"), OpenClSchedule::Bands);
  EXPECT_EQ(parse_opencl_schedule("images"), OpenClSchedule::WholeImage);
  EXPECT_EQ(parse_opencl_schedule("auto"), OpenClSchedule::Auto);
  try {
    parse_opencl_schedule("tiles");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown OpenCL schedule 'tiles' (expected auto, bands or images)");
  }
}

TEST(OpenClProgramCache, ACorruptEntryIsRebuilt) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  const std::filesystem::path dir = fresh_directory("kazeslam_opencl_cache");
  const opencl::DeviceInfo device = opencl::select_device("");
  OpenClOptions uncached;
  uncached.cache_programs = false;
  const opencl::DeviceContext holder(device, uncached);
  const std::string options = opencl::kernel_build_options(device, holder.vector_width());
  const auto build = [&] {
    return opencl::build_program(holder.context(), device, opencl::kernel_source(), options, dir);
  };

  const opencl::BuiltProgram first = build();
  EXPECT_EQ(first.origin, opencl::ProgramOrigin::Built);
  ASSERT_TRUE(std::filesystem::exists(first.cache_file)) << "the platform keeps no program binaries";
  EXPECT_EQ(build().origin, opencl::ProgramOrigin::Cached);

  // Flipped bytes in the middle of the binary.
  {
    std::fstream file(first.cache_file, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(std::filesystem::file_size(first.cache_file) / 2));
    file.write("garbage!", 8);
  }
  EXPECT_EQ(build().origin, opencl::ProgramOrigin::Built);
  EXPECT_EQ(build().origin, opencl::ProgramOrigin::Cached);  // rewritten

  // A truncated entry, and one that is not an entry at all.
  std::filesystem::resize_file(first.cache_file, 100);
  EXPECT_EQ(build().origin, opencl::ProgramOrigin::Built);
  std::ofstream(first.cache_file, std::ios::trunc) << "not a program";
  EXPECT_EQ(build().origin, opencl::ProgramOrigin::Built);
  EXPECT_EQ(build().origin, opencl::ProgramOrigin::Cached);

  // A detector started on a corrupt entry detects as one started on a good one.
  const cv::Mat image = test::textured_image(320, 240);
  OpenClOptions cached;
  cached.program_cache_dir = dir;
  Keypoints expected;
  {
    Detector detector({}, BackendKind::OpenCL, 1, cached);
    expected = detector.detect(image);
  }
  std::filesystem::resize_file(first.cache_file, std::filesystem::file_size(first.cache_file) - 1);
  Detector detector({}, BackendKind::OpenCL, 1, cached);
  EXPECT_TRUE(identical(expected, detector.detect(image)));
  std::filesystem::remove_all(dir);
}

TEST(OpenClProgram, ABuildErrorCarriesTheBuildLog) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  const opencl::DeviceInfo device = opencl::select_device("");
  OpenClOptions uncached;
  uncached.cache_programs = false;
  const opencl::DeviceContext holder(device, uncached);
  const std::string message = test::message_of<std::runtime_error>([&] {
    opencl::build_program(holder.context(), device, "__kernel void broken(__global float* a) { a[0] = b; }",
                          opencl::kernel_build_options(device, holder.vector_width()), {});
  });
  EXPECT_NE(message.find("CL_BUILD_PROGRAM_FAILURE"), std::string::npos) << message;
  const std::size_t log = message.find("build log:\n");
  ASSERT_NE(log, std::string::npos) << message;
  EXPECT_GT(message.size(), log + 20) << "the build log is empty: " << message;
}

TEST(OpenClDevice, AnUnknownDeviceGivesAClearError) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  OpenClOptions by_name;
  by_name.device = "no-such-device";
  std::string message = test::message_of<std::runtime_error>([&] { Detector({}, BackendKind::OpenCL, 1, by_name); });
  EXPECT_NE(message.find("no OpenCL device matches 'no-such-device'"), std::string::npos) << message;
  EXPECT_NE(message.find(opencl::list_devices().front().name), std::string::npos) << message;

  OpenClOptions by_index;
  by_index.device = "99";
  message = test::message_of<std::runtime_error>([&] { Detector({}, BackendKind::OpenCL, 1, by_index); });
  EXPECT_NE(message.find("no OpenCL device with index 99"), std::string::npos) << message;
}

TEST(OpenClDevice, TheEnvironmentSelectsTheDevice) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  {
    const test::ScopedEnvironmentVariable variable("KAZESLAM_OPENCL_DEVICE", "no-such-device");
    const std::string message = test::message_of<std::runtime_error>([] { Detector({}, BackendKind::OpenCL, 1); });
    EXPECT_NE(message.find("$KAZESLAM_OPENCL_DEVICE"), std::string::npos) << message;
    OpenClOptions explicit_device;
    explicit_device.device = "0";  // the option wins over the variable
    EXPECT_NO_THROW(Detector({}, BackendKind::OpenCL, 1, explicit_device));
  }
  const test::ScopedEnvironmentVariable variable("KAZESLAM_OPENCL_DEVICE", "0");
  EXPECT_EQ(opencl::select_device("").index, 0u);
  const std::string name = opencl::list_devices().front().name;
  EXPECT_NE(Detector({}, BackendKind::OpenCL, 1).backend_description().find(name), std::string::npos);
}

TEST(OpenClBackend, AnImageBeyondTheDeviceMemoryGivesAClearError) {
  KAZESLAM_SKIP_WITHOUT_OPENCL();
  const auto backend = make_backend(BackendKind::OpenCL);
  StageTimes times;
  // Far beyond any device: the buffers are checked before the image is touched.
  const ScaleSpacePlan plan = make_plan({}, 200000, 200000);
  const std::string message = test::message_of<std::runtime_error>([&] { backend->compute(plan, cv::Mat1f(), times); });
  EXPECT_NE(message.find("out of OpenCL device memory"), std::string::npos) << message;
}

TEST(OpenClErrors, StatusCodesAreNamed) {
  EXPECT_EQ(opencl::error_name(CL_OUT_OF_RESOURCES), "CL_OUT_OF_RESOURCES");
  EXPECT_EQ(opencl::error_name(-1001), "CL_PLATFORM_NOT_FOUND_KHR");
  const std::string message = test::message_of<std::runtime_error>([] { opencl::check(CL_INVALID_KERNEL_NAME, "clCreateKernel(x)"); });
  EXPECT_EQ(message, "clCreateKernel(x) failed: CL_INVALID_KERNEL_NAME (-46)");
  EXPECT_NO_THROW(opencl::check(CL_SUCCESS, "nothing"));
}

TEST(Backends, NamesRoundTrip) {
  for (BackendKind kind : {BackendKind::Reference, BackendKind::Cpu, BackendKind::OpenCL, BackendKind::Auto}) {
    EXPECT_EQ(parse_backend(to_string(kind)), kind);
  }
  EXPECT_THROW(parse_backend("gpu"), std::invalid_argument);
}

TEST(AutoBackend, PicksAnOpenClGpuElseCpuAndSaysWhich) {
  Detector detector({}, BackendKind::Auto, 1);
  bool gpu = false;
  try {
    gpu = opencl::select_device("").is_gpu();
  } catch (const std::runtime_error&) {
    gpu = false;  // no platform
  }
  EXPECT_EQ(detector.backend_kind(), gpu ? BackendKind::OpenCL : BackendKind::Cpu);
  const std::string& description = detector.backend_description();
  EXPECT_EQ(description.rfind(gpu ? "auto: opencl on " : "auto: cpu (no OpenCL GPU: ", 0), 0u) << description;
  EXPECT_FALSE(detector.detect(test::textured_image(160, 120)).empty());
}

}  // namespace
}  // namespace kazeslam::scalespace
