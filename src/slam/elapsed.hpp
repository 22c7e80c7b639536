// Milliseconds since construction, for the per-stage times of the tracker's frame statistics.
#pragma once

#include <chrono>

namespace kazeslam::slam {

class Elapsed {
 public:
  double ms() const { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace kazeslam::slam
