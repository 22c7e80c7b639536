// How many bands of rows a pass splits into when each band recomputes some rows of its neighbours (the
// FED's row wavefront, cpu::fed_band and the opencl backend's smooth_and_diffuse_in_bands; the opencl
// backend's hessian_in_bands), so that both backends divide the work by the same model.
#pragma once

#include <algorithm>

namespace kazeslam::scalespace {

// Bands for an image `rows` tall on `threads` threads when a band redoes `recomputed_rows` rows' worth
// of work next to each neighbour: its time is about (rows / bands + recomputed_rows per neighbour) times
// the rounds the threads need. The fewest bands with the least time among 1, threads and 2 threads.
inline int band_count(int rows, double recomputed_rows, int threads) {
  const auto time = [&](int bands) {
    const int rounds = (bands + threads - 1) / threads;
    const int neighbours = std::min(bands - 1, 2);
    return rounds * (static_cast<double>(rows) / bands + neighbours * recomputed_rows);
  };
  int best = 1;
  for (int bands : {threads, 2 * threads}) {
    if (bands <= rows && time(bands) < time(best)) best = bands;
  }
  return best;
}

// The FED's bands: next to each neighbour a band recomputes a triangle of its rows, one row fewer per
// step, (steps - 1) / 2 rows' worth over the steps. On 2 threads even the deep octaves' levels, 60 rows
// and 17 to 29 steps, run in 2 bands, though 40% of their rows are computed twice. The model is
// optimistic there (1.45x for 24 steps); measured on the cpu backend in isolation, medians of 300 runs:
// 80x60 with 24 steps 1.1-1.2x, 160x120 with 10 steps 1.4x faster than one band.
inline int fed_band_count(int rows, int steps, int threads) { return band_count(rows, (steps - 1) / 2.0, threads); }

}  // namespace kazeslam::scalespace
