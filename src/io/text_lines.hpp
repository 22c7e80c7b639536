// Line-oriented parsing shared by the dataset readers: fields, numbers and stamps, with errors that name
// `file:line`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace kazeslam::io::detail {

// A problem with one line; for_each_data_line() prefixes it with `file:line: `.
class LineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The words of `line` between blanks (spaces, tabs, '\r').
std::vector<std::string_view> split_words(std::string_view line);

// The comma-separated fields of `line`, each trimmed of blanks; empty fields are kept, so that a value left
// out reads as an error instead of shifting the columns after it.
std::vector<std::string_view> split_commas(std::string_view line);

std::string_view trim(std::string_view text);

// A finite number (an explicit '+' is accepted); throws LineError "not a number: 'TEXT' (WHAT)".
double parse_number(std::string_view text, std::string_view what);
std::int64_t parse_integer(std::string_view text, std::string_view what);

// EuRoC's integer nanosecond stamps in seconds. Whole seconds and the fraction convert separately, so the
// result is rounded once, to the double's resolution (about 0.2 us at today's epoch).
double seconds_from_nanoseconds(std::int64_t nanoseconds);

// Shortest text that reads back as the same double, independent of the locale.
std::string format_number(double value);

// Calls `parse_line(line, line_number)` for every line that is neither blank nor a '#' comment, and turns a
// LineError it throws into std::runtime_error "FILE:LINE: message". Throws std::runtime_error naming the
// file when it does not exist or cannot be read.
void for_each_data_line(const std::filesystem::path& path,
                        const std::function<void(std::string_view line, std::size_t line_number)>& parse_line);

// Checks that each stamp is larger than the one before; the message names the line of the earlier stamp.
class StampOrder {
 public:
  void check(double stamp, std::size_t line_number);

 private:
  bool has_previous_ = false;
  double previous_stamp_ = 0.0;
  std::size_t previous_line_ = 0;
};

}  // namespace kazeslam::io::detail
