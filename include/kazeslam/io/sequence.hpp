// Image sequences with stamps, optional ground truth and a calibration: TUM RGB-D folders, EuRoC MAV
// folders, plain folders of images and video files, behind one interface that loads frames on demand.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "kazeslam/eval/trajectory.hpp"
#include "kazeslam/io/calibration.hpp"

namespace kazeslam::io {

enum class ImageMode { Grey, Colour };  // 8-bit, one channel or BGR

enum class SequenceLayout {
  TumRgbList,       // rgb.txt: `timestamp filename`
  TumAssociations,  // associate.py output: `t_rgb rgb/x.png t_depth depth/y.png`
  Euroc,            // mav0/cam0/data.csv
  ImageFolder,      // images sorted by name, stamps i / fps
  Video,            // a file cv::VideoCapture decodes
};

// "tum-rgb", "tum-associations", "euroc", "image-folder", "video".
std::string_view layout_name(SequenceLayout layout);

// A frame whose listed image file is not on disk; the sequence still opens and keeps the frame's stamp.
struct MissingFrame {
  std::size_t index = 0;
  std::filesystem::path path;
};

// The outcome of Sequence::try_load(): an image, or the reason there is none (naming the file).
struct FrameLoad {
  cv::Mat image;
  std::string error;
  explicit operator bool() const { return !image.empty(); }
};

struct SequenceOptions {
  // Replaces whatever the dataset carries (its YAML, EuRoC's sensor.yaml, the preset of a TUM folder name).
  std::optional<Calibration> calibration;
  // Where that calibration came from, as Sequence::calibration_source() then says ("--preset fr2").
  std::string calibration_source = "caller";
  // The frame rate of an image folder (else calibration->fps); for a video it replaces the file's timing.
  std::optional<double> fps;
  // When false, a sequence for which no calibration is known opens with calibration() == nullptr, so that
  // it can be inspected; by default opening it throws.
  bool require_calibration = true;
};

// What a reader knows about a sequence once it has parsed it; the frames themselves stay with the reader.
struct SequenceInfo {
  SequenceLayout layout = SequenceLayout::ImageFolder;
  std::filesystem::path path;
  std::string name;
  std::vector<double> stamps;  // strictly increasing, seconds
  std::vector<MissingFrame> missing;
  std::optional<eval::Trajectory> ground_truth;
  std::optional<Calibration> calibration;
  std::string calibration_source;
};

// Frames are numbered 0 .. size() - 1 with strictly increasing stamps. Loading is not thread-safe: a video
// sequence decodes sequentially and keeps its decoder between calls.
class Sequence {
 public:
  virtual ~Sequence();
  Sequence(const Sequence&) = delete;
  Sequence& operator=(const Sequence&) = delete;

  SequenceLayout layout() const { return info_.layout; }
  const std::string& name() const { return info_.name; }  // the folder's or the video's name
  const std::filesystem::path& path() const { return info_.path; }

  std::size_t size() const { return info_.stamps.size(); }
  double timestamp(std::size_t index) const;  // seconds; throws std::out_of_range
  const std::vector<double>& timestamps() const { return info_.stamps; }
  double duration() const;  // last stamp - first stamp; 0 below two frames
  double rate() const;      // mean frames per second, (size() - 1) / duration(); 0 below two frames

  // The image file of the frame, or "VIDEO frame N" for a video.
  virtual std::string frame_description(std::size_t index) const = 0;

  // The frame's image; throws std::runtime_error naming the file when it is missing or cannot be decoded,
  // std::out_of_range for an index past the end.
  cv::Mat load(std::size_t index, ImageMode mode = ImageMode::Grey);
  // As load(), but a missing or undecodable image comes back as an empty FrameLoad with the reason.
  FrameLoad try_load(std::size_t index, ImageMode mode = ImageMode::Grey);

  // Listed frames whose files were not on disk when the sequence was opened, by index.
  const std::vector<MissingFrame>& missing_frames() const { return info_.missing; }
  // The dataset's ground truth, or nullptr: camera poses for TUM (groundtruth.txt), body (IMU) poses for
  // EuRoC (state_groundtruth_estimate0; cam0 sits T_BS away from them).
  const eval::Trajectory* ground_truth() const { return info_.ground_truth ? &*info_.ground_truth : nullptr; }
  // nullptr only when opened with require_calibration = false and no calibration was found.
  const Calibration* calibration() const { return info_.calibration ? &*info_.calibration : nullptr; }
  // Where the calibration came from: "caller", "preset fr1 (from the folder name)", a file, or "none".
  const std::string& calibration_source() const { return info_.calibration_source; }

 protected:
  explicit Sequence(SequenceInfo info);
  // Throws std::out_of_range naming the sequence for an index past the end.
  void check_index(std::size_t index) const;

 private:
  // Decodes frame `index` (in range); throws std::runtime_error naming the file on failure.
  virtual cv::Mat read_image(std::size_t index, ImageMode mode) = 0;

  SequenceInfo info_;
};

// Picks the reader from what is at `path`: a directory with rgb.txt or an associations file (associations.txt,
// associate.txt, association.txt) -> TUM; a directory with mav0/ -> EuRoC; a directory holding images ->
// image folder; a file with a video extension -> video; a .txt file -> the TUM list it is. Throws
// std::runtime_error "unknown sequence layout: PATH (expected ...)" for anything else, and the readers'
// errors (naming file and line) for bad datasets.
std::unique_ptr<Sequence> open_sequence(const std::filesystem::path& path, const SequenceOptions& options = {});

// TUM RGB-D: `directory_or_list` is the dataset folder (rgb.txt preferred over an associations file) or the
// list file itself; `#` lines are comments and each line holds `timestamp filename` (rgb.txt) or
// `t_rgb rgb t_depth depth` (associations, the rgb columns are used) throughout. groundtruth.txt is optional.
// Calibration: the caller's, else calibration.yaml or camera.yaml in the folder, else the preset that the
// folder's name implies (freiburg1/2/3 -> fr1/fr2/fr3).
std::unique_ptr<Sequence> open_tum_sequence(const std::filesystem::path& directory_or_list,
                                            const SequenceOptions& options = {});

// EuRoC MAV (ASL layout): mav0/cam0/data.csv (`timestamp [ns],filename`, images in mav0/cam0/data/),
// calibration from mav0/cam0/sensor.yaml, optional ground truth from mav0/state_groundtruth_estimate0.
std::unique_ptr<Sequence> open_euroc_sequence(const std::filesystem::path& directory,
                                              const SequenceOptions& options = {});

// The images directly in `directory` (.png, .jpg, .jpeg, .bmp, .tif, .tiff, .pgm, .ppm, .webp), sorted by
// name with runs of digits compared as numbers (img2 before img10), stamped i / fps.
std::unique_ptr<Sequence> open_image_folder(const std::filesystem::path& directory,
                                            const SequenceOptions& options = {});

// A video file. Opening decodes it once to count the frames (container frame counts are estimates) and to
// take each frame's CAP_PROP_POS_MSEC; when those do not increase, or options.fps is given, stamps are
// i / fps. Frames are decoded forwards on demand; going back reopens the file.
std::unique_ptr<Sequence> open_video(const std::filesystem::path& file, const SequenceOptions& options = {});

}  // namespace kazeslam::io
