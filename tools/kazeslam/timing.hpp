// Timing helpers of the command-line tools: a wall-clock timer, medians, and stage-time reports.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "kazeslam/scalespace/backend.hpp"

namespace kazeslam::cli {

class Timer {
 public:
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

struct Summary {
  double median = 0;
  double min = 0;
  double max = 0;
};

Summary summarise(std::vector<double> values);
scalespace::StageTimes median_stage_times(const std::vector<scalespace::StageTimes>& runs);
std::string stage_times_json(const scalespace::StageTimes& t);
std::string stage_times_text(const scalespace::StageTimes& t);
std::string json_escape(const std::string& text);
int tbb_default_threads();

}  // namespace kazeslam::cli
