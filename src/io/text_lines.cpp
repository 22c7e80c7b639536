#include "io/text_lines.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <type_traits>

namespace kazeslam::io::detail {

namespace {

constexpr std::string_view kBlanks = " \t\r\n";

bool is_blank_or_comment(std::string_view line) {
  const std::size_t first = line.find_first_not_of(kBlanks);
  return first == std::string_view::npos || line[first] == '#';
}

// from_chars rejects the explicit '+' that other writers (and Python's float()) produce.
std::string_view without_plus(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-') text.remove_prefix(1);
  return text;
}

template <typename Number>
Number parse(std::string_view text, std::string_view what) {
  const std::string_view digits = without_plus(text);
  Number value{};
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  const auto fail = [&](std::string_view problem) {
    std::string message(problem);
    message.append(": '").append(text).append("' (").append(what).append(")");
    return LineError(message);
  };
  if (error == std::errc::result_out_of_range) throw fail("value out of range");
  if (error != std::errc() || end != digits.data() + digits.size()) throw fail("not a number");
  if constexpr (std::is_floating_point_v<Number>) {
    if (!std::isfinite(value)) throw fail("non-finite value");
  }
  return value;
}

}  // namespace

std::string_view trim(std::string_view text) {
  const std::size_t first = text.find_first_not_of(kBlanks);
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(kBlanks) - first + 1);
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t pos = 0;
  while ((pos = line.find_first_not_of(kBlanks, pos)) != std::string_view::npos) {
    const std::size_t end = std::min(line.find_first_of(kBlanks, pos), line.size());
    words.push_back(line.substr(pos, end - pos));
    pos = end;
  }
  return words;
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = line.find(',', pos);
    fields.push_back(trim(line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos)));
    if (comma == std::string_view::npos) return fields;
    pos = comma + 1;
  }
}

double parse_number(std::string_view text, std::string_view what) { return parse<double>(text, what); }

std::int64_t parse_integer(std::string_view text, std::string_view what) { return parse<std::int64_t>(text, what); }

double seconds_from_nanoseconds(std::int64_t nanoseconds) {
  constexpr std::int64_t kPerSecond = 1'000'000'000;
  return static_cast<double>(nanoseconds / kPerSecond) + static_cast<double>(nanoseconds % kPerSecond) * 1e-9;
}

std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (error != std::errc()) throw std::logic_error("to_chars failed for a double");
  return {buffer.data(), end};
}

void for_each_data_line(const std::filesystem::path& path,
                        const std::function<void(std::string_view line, std::size_t line_number)>& parse_line) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("file not found: " + path.string());
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (is_blank_or_comment(line)) continue;
    try {
      parse_line(line, line_number);
    } catch (const LineError& e) {
      throw std::runtime_error(path.string() + ":" + std::to_string(line_number) + ": " + e.what());
    }
  }
  if (in.bad()) throw std::runtime_error("error while reading " + path.string());
}

void StampOrder::check(double stamp, std::size_t line_number) {
  if (has_previous_ && stamp == previous_stamp_) {
    throw LineError("duplicate stamp " + format_number(stamp) + " (also on line " + std::to_string(previous_line_) +
                    ")");
  }
  if (has_previous_ && stamp < previous_stamp_) {
    throw LineError("stamp " + format_number(stamp) + " does not follow stamp " + format_number(previous_stamp_) +
                    " of line " + std::to_string(previous_line_) + " (stamps must be strictly increasing)");
  }
  has_previous_ = true;
  previous_stamp_ = stamp;
  previous_line_ = line_number;
}

}  // namespace kazeslam::io::detail
