// kazeslam repeatability: detector repeatability on Oxford affine sequences (img1..img6, H1to2p..H1to6p),
// image 1 against each of images 2..6, for several detectors (protocol: docs/repeatability.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "kazeslam/eval/repeatability.hpp"
#include "kazeslam/io/image_file.hpp"
#include "kazeslam/scalespace/feature2d.hpp"
#include "timing.hpp"

namespace kazeslam::cli {

namespace {

constexpr int kImagesPerSequence = 6;
const char* const kDetectorNames = "akaze, opencv-akaze, fast, orb, brisk, gftt, random";

struct RepeatabilityArgs {
  std::vector<std::string> sequences;
  std::vector<std::string> detectors = {"akaze", "opencv-akaze", "fast", "orb", "brisk", "gftt"};
  std::string backend = "cpu";
  bool json = false;
  int max_keypoints = 0;
};

// Uniformly random positions of diameter 7 (FAST's size), independent in every image: the repeatability that
// chance alone gives a fixed-size detector at this density, under the protocol's pixel tolerance.
class RandomKeypoints : public cv::Feature2D {
 public:
  explicit RandomKeypoints(int count) : count_(count) {}
  void detect(cv::InputArray image, std::vector<cv::KeyPoint>& keypoints, cv::InputArray) override {
    const cv::Size size = image.size();
    std::uniform_real_distribution<float> x(0.0f, static_cast<float>(size.width - 1));
    std::uniform_real_distribution<float> y(0.0f, static_cast<float>(size.height - 1));
    keypoints.clear();
    for (int i = 0; i < count_; ++i) keypoints.emplace_back(x(rng_), y(rng_), 7.0f);
  }

 private:
  int count_;
  std::mt19937 rng_{20050101};
};

// Each detector with its defaults, except that a positive max_keypoints raises the built-in caps of ORB (500)
// and GFTT (1000) to it; the cap itself is applied to every detector by keep_strongest.
cv::Ptr<cv::Feature2D> make_detector(const std::string& name, scalespace::BackendKind backend, int max_keypoints) {
  if (name == "akaze") return scalespace::AkazeFeature2D::create({}, backend);
  if (name == "opencv-akaze") return cv::AKAZE::create();
  if (name == "fast") return cv::FastFeatureDetector::create();
  if (name == "orb") return cv::ORB::create(max_keypoints > 0 ? max_keypoints : 500);
  if (name == "brisk") return cv::BRISK::create();
  if (name == "gftt") return cv::GFTTDetector::create(max_keypoints > 0 ? max_keypoints : 1000, 0.01, 1, 3, true);
  if (name == "random") return cv::makePtr<RandomKeypoints>(max_keypoints > 0 ? max_keypoints : 1000);
  throw std::invalid_argument("unknown detector '" + name + "' (known: " + std::string(kDetectorNames) + ")");
}

// The max_keypoints strongest by response; the stable sort keeps the detector's own order among ties.
void keep_strongest(std::vector<cv::KeyPoint>& keypoints, int max_keypoints) {
  if (max_keypoints <= 0 || keypoints.size() <= static_cast<std::size_t>(max_keypoints)) return;
  std::stable_sort(keypoints.begin(), keypoints.end(),
                   [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  keypoints.resize(static_cast<std::size_t>(max_keypoints));
}

struct Sequence {
  std::filesystem::path directory;
  std::array<std::filesystem::path, kImagesPerSequence> images;
  std::array<cv::Matx33d, kImagesPerSequence - 1> homographies;  // H1to2p .. H1to6p
};

// Checks every file (and reads the homographies) first, so that a typo in the last directory does not surface
// after minutes of detection.
Sequence locate_sequence(const std::filesystem::path& directory) {
  if (!std::filesystem::is_directory(directory))
    throw std::runtime_error("sequence directory not found: " + directory.string());
  Sequence sequence{directory, {}, {}};
  for (int n = 1; n <= kImagesPerSequence; ++n) {
    const std::filesystem::path image = directory / ("img" + std::to_string(n) + ".png");
    if (!std::filesystem::exists(image)) throw std::runtime_error("image not found: " + image.string());
    sequence.images[static_cast<std::size_t>(n - 1)] = image;
    if (n == 1) continue;
    sequence.homographies[static_cast<std::size_t>(n - 2)] =
        eval::read_homography(directory / ("H1to" + std::to_string(n) + "p"));
  }
  return sequence;
}

struct DetectorRow {
  std::string detector;
  std::array<std::size_t, kImagesPerSequence> keypoints{};
  std::array<eval::RepeatabilityResult, kImagesPerSequence - 1> pairs{};  // img1 against img2 .. img6
};

std::vector<DetectorRow> evaluate(const Sequence& sequence, const RepeatabilityArgs& args,
                                  scalespace::BackendKind backend) {
  std::array<cv::Mat, kImagesPerSequence> images;
  for (std::size_t i = 0; i < images.size(); ++i) {
    images[i] = io::read_image(sequence.images[i], cv::IMREAD_GRAYSCALE);
  }

  std::vector<DetectorRow> rows;
  for (const std::string& name : args.detectors) {
    const cv::Ptr<cv::Feature2D> detector = make_detector(name, backend, args.max_keypoints);
    std::array<std::vector<cv::KeyPoint>, kImagesPerSequence> keypoints;
    DetectorRow row{name, {}, {}};
    for (std::size_t i = 0; i < images.size(); ++i) {
      try {
        detector->detect(images[i], keypoints[i]);
      } catch (const cv::Exception& e) {  // OpenCV's detectors assert on images too small for their pyramids
        throw std::runtime_error(name + " failed on " + sequence.images[i].string() + " (" +
                                 std::to_string(images[i].cols) + "x" + std::to_string(images[i].rows) + "): " +
                                 e.what());
      }
      keep_strongest(keypoints[i], args.max_keypoints);
      row.keypoints[i] = keypoints[i].size();
    }
    for (std::size_t i = 0; i < row.pairs.size(); ++i) {
      row.pairs[i] = eval::repeatability(keypoints[0], keypoints[i + 1], sequence.homographies[i], images[0].size(),
                                         images[i + 1].size());
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void print_table(const Sequence& sequence, const std::vector<DetectorRow>& rows) {
  std::cout << sequence.directory.filename().string() << " (" << sequence.directory.string() << ")\n"
            << std::left << std::setw(14) << "detector" << std::right << std::setw(9) << "kp img1";
  for (int n = 2; n <= kImagesPerSequence; ++n) std::cout << std::setw(15) << "img" + std::to_string(n);
  std::cout << "\n";
  for (const DetectorRow& row : rows) {
    std::cout << std::left << std::setw(14) << row.detector << std::right << std::setw(9) << row.keypoints[0];
    for (const eval::RepeatabilityResult& pair : row.pairs) {
      std::ostringstream cell;
      cell << std::fixed << std::setprecision(1) << 100.0 * pair.repeatability << "% (" << pair.correspondences << ")";
      std::cout << std::setw(15) << cell.str();
    }
    std::cout << "\n";
  }
  std::cout << "\n";
}

std::string sequence_json(const Sequence& sequence, const std::vector<DetectorRow>& rows) {
  std::ostringstream out;
  out << std::setprecision(6) << "{\"sequence\":\"" << json_escape(sequence.directory.filename().string())
      << "\",\"path\":\"" << json_escape(sequence.directory.string()) << "\",\"detectors\":[";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const DetectorRow& row = rows[r];
    out << (r ? "," : "") << "{\"detector\":\"" << row.detector << "\",\"keypoints\":[";
    for (std::size_t i = 0; i < row.keypoints.size(); ++i) out << (i ? "," : "") << row.keypoints[i];
    out << "],\"pairs\":[";
    for (std::size_t i = 0; i < row.pairs.size(); ++i) {
      const eval::RepeatabilityResult& pair = row.pairs[i];
      out << (i ? "," : "") << "{\"image\":" << i + 2 << ",\"n1\":" << pair.n1 << ",\"n2\":" << pair.n2
          << ",\"correspondences\":" << pair.correspondences << ",\"repeatability\":" << pair.repeatability << "}";
    }
    out << "]}";
  }
  out << "]}";
  return out.str();
}

void run(const RepeatabilityArgs& args) {
  if (args.max_keypoints < 0) throw std::invalid_argument("--max-keypoints must be 0 (no cap) or positive");
  const scalespace::BackendKind backend = scalespace::parse_backend(args.backend);
  for (const std::string& name : args.detectors) make_detector(name, backend, args.max_keypoints);  // names first
  std::vector<Sequence> sequences;
  for (const std::string& directory : args.sequences) sequences.push_back(locate_sequence(directory));

  if (args.json) std::cout << "{\"max_keypoints\":" << args.max_keypoints << ",\"sequences\":[";
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const std::vector<DetectorRow> rows = evaluate(sequences[s], args, backend);
    if (args.json) {
      std::cout << (s ? "," : "") << sequence_json(sequences[s], rows) << std::flush;
    } else {
      print_table(sequences[s], rows);
    }
  }
  if (args.json) std::cout << "]}\n";
}

}  // namespace

void add_repeatability_command(CLI::App& app) {
  auto args = std::make_shared<RepeatabilityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "repeatability",
      "Detector repeatability on Oxford sequences (Mikolajczyk et al. 2005): img1 against img2..img6; each cell is "
      "repeatability% (correspondences)");
  cmd->add_option("sequences", args->sequences, "Sequence directories with img1..img6.png and H1to2p..H1to6p")
      ->required();
  cmd->add_option("--detectors", args->detectors, std::string("Comma-separated: ") + kDetectorNames)
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--backend", args->backend,
                  "Scale-space backend of the akaze detector: reference, cpu, opencl or auto")
      ->capture_default_str();
  cmd->add_option("--max-keypoints", args->max_keypoints,
                  "Keep each detector's N strongest by response (0: each detector's own defaults)")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object instead of the tables");
  cmd->callback([args] { run(*args); });
}

}  // namespace kazeslam::cli
