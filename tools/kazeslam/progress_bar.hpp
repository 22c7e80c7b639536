// A one-line progress bar with frames per second on standard error, drawn only when it is a terminal so
// that logs and pipes stay clean.
#pragma once

#include <chrono>
#include <cstddef>

namespace kazeslam::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::size_t total);
  ~ProgressBar();  // ends the line
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // `done` frames of `total`, of which `dropped` were dropped; redraws at most ten times a second.
  void update(std::size_t done, std::size_t dropped = 0);

 private:
  void draw(std::size_t done, std::size_t dropped);

  std::size_t total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace kazeslam::cli
