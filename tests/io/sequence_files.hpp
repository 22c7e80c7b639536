// Small generated datasets for the io tests: a fresh directory per test under the system's temp directory,
// removed afterwards, with writers for TUM and EuRoC folders and frames whose grey level tells them apart.
#pragma once

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace kazeslam::io::test {

namespace fs = std::filesystem;

constexpr int kFrameWidth = 64;
constexpr int kFrameHeight = 48;

// The grey level of generated frame `index`, far enough apart to survive JPEG compression.
inline int level_of(std::size_t index) { return 10 + 20 * static_cast<int>(index); }

inline cv::Mat frame_image(std::size_t index) {
  const double level = level_of(index);
  return cv::Mat(kFrameHeight, kFrameWidth, CV_8UC3, cv::Scalar(level, level, level));
}

// The sensor.yaml of EuRoC's MH_01_easy cam0, comments, multi-line matrix and all.
inline const char* const kEurocSensorYaml = R"(%YAML:1.0
# General sensor definitions.
sensor_type: camera
comment: VI-Sensor cam0 (MT9M034)

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,
         0.0, 0.0, 0.0, 1.0]

# Camera specific definitions.
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
)";

constexpr long long kEurocFirstStampNs = 1403636579763555584LL;
constexpr long long kEurocFramePeriodNs = 50'000'000LL;  // 20 Hz
constexpr double kTumFirstStamp = 1305031102.175304;

class SequenceFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("kazeslam_io_") + info->test_suite_name() + "_" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';  // parameterised tests are named "Prefix/Suite.Test/0"
    }
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write_text(const fs::path& relative, const std::string& content) const {
    const fs::path path = dir_ / relative;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << content;
    return path;
  }

  fs::path write_frame(const fs::path& relative, std::size_t index) const {
    const fs::path path = dir_ / relative;
    fs::create_directories(path.parent_path());
    if (!cv::imwrite(path.string(), frame_image(index))) ADD_FAILURE() << "cannot write " << path;
    return path;
  }

  static std::string tum_stamp(std::size_t index) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(6) << kTumFirstStamp + static_cast<double>(index) / 30.0;
    return out.str();
  }

  // A TUM folder with rgb.txt (`rgb_list` false: an associations.txt instead), `count` frames at 30 Hz and
  // a ground truth at 100 Hz covering them.
  fs::path write_tum_folder(const std::string& name, std::size_t count, bool rgb_list = true) const {
    std::ostringstream list;
    list << "# color images\n# timestamp filename\n";
    for (std::size_t i = 0; i < count; ++i) {
      const std::string stamp = tum_stamp(i);
      write_frame(fs::path(name) / "rgb" / (stamp + ".png"), i);
      list << stamp << " rgb/" << stamp << ".png";
      if (!rgb_list) list << ' ' << stamp << " depth/" << stamp << ".png";
      list << '\n';
    }
    write_text(fs::path(name) / (rgb_list ? "rgb.txt" : "associations.txt"), list.str());
    std::ostringstream ground_truth;
    ground_truth << "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n" << std::fixed
                 << std::setprecision(4);
    for (std::size_t i = 0; i < count * 4; ++i) {
      ground_truth << kTumFirstStamp - 0.005 + static_cast<double>(i) * 0.01 << ' ' << 0.01 * static_cast<double>(i)
                   << " 0 1 0 0 0 1\n";
    }
    write_text(fs::path(name) / "groundtruth.txt", ground_truth.str());
    return dir_ / name;
  }

  // An EuRoC folder: mav0/cam0 with data.csv, data/*.png and sensor.yaml, and a ground-truth state.
  fs::path write_euroc_folder(const std::string& name, std::size_t count) const {
    const fs::path mav0 = fs::path(name) / "mav0";
    std::ostringstream list;
    list << "#timestamp [ns],filename\n";
    std::ostringstream ground_truth;
    ground_truth << std::setprecision(10)
                 << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
                    "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
                    "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
                    "b_a_RS_S_z [m s^-2]\n";
    for (std::size_t i = 0; i < count; ++i) {
      const std::string stamp = std::to_string(kEurocFirstStampNs + static_cast<long long>(i) * kEurocFramePeriodNs);
      write_frame(mav0 / "cam0" / "data" / (stamp + ".png"), i);
      list << stamp << ',' << stamp << ".png\r\n";  // EuRoC's files have DOS line ends
      ground_truth << stamp << ',' << 4.688319 + 0.1 * static_cast<double>(i)
                   << ",-1.786938,0.783338,0.0,1.0,0.0,0.0,-0.027876,0.033207,0.800006,-0.003172,0.021267,"
                      "0.078502,-0.025266,0.136696,0.075593\n";
    }
    write_text(mav0 / "cam0" / "data.csv", list.str());
    write_text(mav0 / "cam0" / "sensor.yaml", kEurocSensorYaml);
    write_text(mav0 / "state_groundtruth_estimate0" / "data.csv", ground_truth.str());
    return dir_ / name;
  }

  fs::path dir_;
};

}  // namespace kazeslam::io::test
