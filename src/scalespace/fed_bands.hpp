// How many bands of rows the FED of one level splits into when each band runs all the level's steps
// as a row wavefront (the cpu backend's cpu::fed_band, the opencl backend's fed_steps_in_bands on CPU
// devices), so that both backends divide the work by the same model.
#pragma once

#include <algorithm>

namespace kazeslam::scalespace {

// Bands for an image `rows` tall with `steps` steps on `threads` threads. Next to each neighbour, a
// band recomputes a triangle of its rows, (steps - 1) / 2 rows' worth over the steps, so its time is
// about (rows / bands + (steps - 1) / 2 per neighbour) times the rounds the threads need. The fewest
// bands with the least time: on 2 threads even the deep octaves' levels, 60 rows and 17 to 29 steps,
// run in 2 bands, though 40% of their rows are computed twice. The model is optimistic there (1.45x for
// 24 steps); measured on the cpu backend in isolation, medians of 300 runs: 80x60 with 24 steps
// 1.1-1.2x, 160x120 with 10 steps 1.4x faster than one band.
inline int fed_band_count(int rows, int steps, int threads) {
  const auto time = [&](int bands) {
    const int rounds = (bands + threads - 1) / threads;
    const int neighbours = std::min(bands - 1, 2);
    return rounds * (static_cast<double>(rows) / bands + neighbours * (steps - 1) / 2.0);
  };
  int best = 1;
  for (int bands : {threads, 2 * threads}) {
    if (bands <= rows && time(bands) < time(best)) best = bands;
  }
  return best;
}

}  // namespace kazeslam::scalespace
