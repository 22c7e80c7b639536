#include "io/yaml_entries.hpp"

#include <algorithm>
#include <fstream>
#include <utility>

#include "io/text_lines.hpp"

namespace kazeslam::io::detail {

namespace fs = std::filesystem;

namespace {

std::string_view without_comment(std::string_view line) { return line.substr(0, line.find('#')); }

}  // namespace

YamlEntries::YamlEntries(const fs::path& path, std::span<const std::string_view> keys, std::string_view what)
    : path_(path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(std::string(what) + " not found: " + path.string());
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::string line;
  std::size_t line_number = 0;
  const auto where = [&](std::size_t at) { return path.string() + ":" + std::to_string(at) + ": "; };
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view content = without_comment(line);
    const std::size_t colon = content.find(':');
    if (content.empty() || content.front() == ' ' || content.front() == '\t' || colon == std::string_view::npos) {
      continue;
    }
    const std::string key(trim(content.substr(0, colon)));  // `line` is reused for a list's next lines
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) continue;
    if (const auto previous = entries_.find(key); previous != entries_.end()) {
      throw std::runtime_error(where(line_number) + key + " given twice (also on line " +
                               std::to_string(previous->second.line) + ")");
    }
    YamlEntry entry{std::string(trim(content.substr(colon + 1))), line_number};
    if (entry.value.starts_with('[')) {
      while (entry.value.find(']') == std::string::npos) {
        if (!std::getline(in, line)) throw std::runtime_error(where(entry.line) + key + ": list not closed with ']'");
        ++line_number;
        entry.value.append(" ").append(trim(without_comment(line)));
      }
    }
    entries_.emplace(key, std::move(entry));
  }
  if (in.bad()) throw std::runtime_error("error while reading " + path.string());
}

const YamlEntry* YamlEntries::find(std::string_view key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : &it->second;
}

const YamlEntry& YamlEntries::require(std::string_view key) const {
  if (const YamlEntry* entry = find(key)) return *entry;
  throw std::runtime_error(path_.string() + ": missing key " + std::string(key));
}

std::runtime_error YamlEntries::error(std::string_view key, const std::string& problem) const {
  std::string where = path_.string();
  if (const YamlEntry* entry = find(key)) where.append(":").append(std::to_string(entry->line));
  return std::runtime_error(where.append(": ").append(key).append(": ").append(problem));
}

double YamlEntries::number(std::string_view key) const {
  try {
    return parse_number(require(key).value, key);
  } catch (const LineError& e) {
    throw error(key, e.what());
  }
}

double YamlEntries::number(std::string_view key, double fallback) const {
  return find(key) ? number(key) : fallback;
}

std::vector<double> YamlEntries::numbers(std::string_view key, std::size_t min_count, std::size_t max_count,
                                         std::string_view meaning) const {
  const std::string& value = require(key).value;
  const auto expected = [&] {
    return "expected " + std::to_string(min_count) +
           (max_count > min_count ? " or " + std::to_string(max_count) : std::string()) + " numbers " +
           std::string(meaning) + ", found ";
  };
  if (!value.starts_with('[') || !value.ends_with(']')) throw error(key, expected() + "'" + value + "'");
  std::vector<double> result;
  try {
    for (std::string_view field : split_commas(std::string_view(value).substr(1, value.size() - 2))) {
      result.push_back(parse_number(field, key));
    }
  } catch (const LineError& e) {
    throw error(key, e.what());
  }
  if (result.size() < min_count || result.size() > max_count) {
    throw error(key, expected() + std::to_string(result.size()));
  }
  return result;
}

void YamlEntries::check_word(std::string_view key, std::span<const std::string_view> accepted) const {
  const YamlEntry* entry = find(key);
  if (!entry) return;
  if (std::find(accepted.begin(), accepted.end(), entry->value) != accepted.end()) return;
  throw error(key, "'" + entry->value + "' is not supported (only " + std::string(accepted.front()) + ")");
}

}  // namespace kazeslam::io::detail
