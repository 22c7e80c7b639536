// The top-level `key: value` entries of a YAML file, the subset of YAML that camera calibration files
// use (ORB-SLAM's settings, EuRoC's sensor.yaml), read by kazeslam itself: OpenCV 4.6's FileStorage
// trips over EuRoC's matrices and tags, asserts on a document that is not a map and loops forever on
// some malformed files (found by the fuzz targets of tests/fuzz). Errors name the file and the line.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace kazeslam::io::detail {

struct YamlEntry {
  std::string value;  // the text after "key:", trimmed, a multi-line `[...]` list joined into one line
  std::size_t line = 0;
};

class YamlEntries {
 public:
  // Reads the entries among `keys`; indented (nested) entries and all other keys are skipped. Throws
  // std::runtime_error "WHAT not found: PATH" (`what`: "calibration file", "file") when it is not a
  // file, and naming file and line for a key given twice or a list without its ']'.
  YamlEntries(const std::filesystem::path& path, std::span<const std::string_view> keys, std::string_view what);

  const YamlEntry* find(std::string_view key) const;
  // Throws "PATH: missing key KEY" when it is absent.
  const YamlEntry& require(std::string_view key) const;
  // "PATH:LINE: KEY: problem" (without the line for an absent key).
  std::runtime_error error(std::string_view key, const std::string& problem) const;

  // The key's finite number; an absent key throws, or gives `fallback` where one is given.
  double number(std::string_view key) const;
  double number(std::string_view key, double fallback) const;
  // `[a, b, ...]` with `min_count` to `max_count` numbers (`meaning` says which, for the message).
  std::vector<double> numbers(std::string_view key, std::size_t min_count, std::size_t max_count,
                              std::string_view meaning) const;
  // Throws when the key is present with a word that is not one of `accepted`.
  void check_word(std::string_view key, std::span<const std::string_view> accepted) const;

 private:
  std::filesystem::path path_;
  std::map<std::string, YamlEntry, std::less<>> entries_;
};

}  // namespace kazeslam::io::detail
