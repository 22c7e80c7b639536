// Wall-clock laps in milliseconds for the per-stage timings.
#pragma once

#include <chrono>

namespace kazeslam::scalespace {

class Stopwatch {
 public:
  // Milliseconds since construction or the previous lap.
  double lap_ms() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace kazeslam::scalespace
