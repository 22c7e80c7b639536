#include "progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace kazeslam::cli {

ProgressBar::ProgressBar(std::size_t total) : total_(total), enabled_(isatty(STDERR_FILENO) == 1 && total > 0) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fputc('\n', stderr);
}

void ProgressBar::update(std::size_t done, std::size_t dropped) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(done, dropped);
}

void ProgressBar::draw(std::size_t done, std::size_t dropped) {
  constexpr std::size_t width = 40;
  const std::size_t filled = width * std::min(done, total_) / total_;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fps = seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0;
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
  std::fprintf(stderr, "\r[%s] %zu/%zu frames  %.1f frames/s", bar.c_str(), done, total_, fps);
  if (dropped > 0) std::fprintf(stderr, "  %zu dropped", dropped);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace kazeslam::cli
