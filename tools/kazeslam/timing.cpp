#include "timing.hpp"

#include <algorithm>
#include <functional>
#include <sstream>
#include <utility>

#include <tbb/info.h>

namespace kazeslam::cli {

namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

using StageField = double scalespace::StageTimes::*;
const std::pair<const char*, StageField> kStages[] = {
    {"contrast", &scalespace::StageTimes::contrast},         {"smoothing", &scalespace::StageTimes::smoothing},
    {"conductivity", &scalespace::StageTimes::conductivity}, {"diffusion", &scalespace::StageTimes::diffusion},
    {"hessian", &scalespace::StageTimes::hessian},           {"candidates", &scalespace::StageTimes::candidates},
    {"selection", &scalespace::StageTimes::selection},
};

}  // namespace

Summary summarise(std::vector<double> values) {
  if (values.empty()) return {};
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return {median_of(values), *lo, *hi};
}

scalespace::StageTimes median_stage_times(const std::vector<scalespace::StageTimes>& runs) {
  scalespace::StageTimes out;
  if (runs.empty()) return out;
  for (const auto& [name, field] : kStages) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.*field);
    out.*field = median_of(v);
  }
  return out;
}

std::string stage_times_json(const scalespace::StageTimes& t) {
  std::ostringstream out;
  out << '{';
  for (const auto& [name, field] : kStages) out << (field == kStages[0].second ? "" : ",") << '"' << name << "\":" << t.*field;
  out << '}';
  return out.str();
}

std::string stage_times_text(const scalespace::StageTimes& t) {
  std::ostringstream out;
  out.precision(3);
  for (const auto& [name, field] : kStages) out << (field == kStages[0].second ? "" : ", ") << name << ' ' << t.*field;
  return out.str();
}

std::string json_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out;
}

int tbb_default_threads() { return tbb::info::default_concurrency(); }

}  // namespace kazeslam::cli
