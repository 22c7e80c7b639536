// Candidate keypoints: the response maxima above the threshold, strictly above their 8 neighbours,
// inside the level's border, appended to the level's slice of the candidate buffer through an atomic
// counter so that only they go back to the host (in arbitrary order: the host sorts them).
// A candidate is (x, y, response bits), the layout of kazeslam::scalespace::Candidate; the level's
// counter is counters[level], its slice holds `capacity` candidates from candidate `first`.
// Work-item (i, j) tests the lanes from column border + i * VECTOR_WIDTH of row border + j.
__kernel void find_candidates(__global const float* response, layout_t g, int border, float threshold,
                              __global uint* counters, int level, __global int* candidates, int first,
                              uint capacity) {
  const int x = border + get_global_id(0) * VECTOR_WIDTH;
  const int y = border + get_global_id(1);
  if (x >= g.x - border || y >= g.y - border) return;
  __global const float* row = response + pixel_offset(g, x, y);
  __global const float* up = row - g.z;
  __global const float* down = row + g.z;
  const floatv v = load(row);
  const intv found = x + LANES < g.x - border && v > threshold && v > load(up - 1) && v > load(up) &&
                     v > load(up + 1) && v > load(row - 1) && v > load(row + 1) && v > load(down - 1) &&
                     v > load(down) && v > load(down + 1);
  if (!any(found)) return;
  // One atomic per work-item rather than per candidate.
  const int* lanes = (const int*)&found;
  uint count = 0;
  for (int lane = 0; lane < VECTOR_WIDTH; ++lane) count += lanes[lane] != 0;
  uint slot = atomic_add(counters + level, count);
  for (int lane = 0; lane < VECTOR_WIDTH && slot < capacity; ++lane) {
    if (!lanes[lane]) continue;
    __global int* candidate = candidates + 3 * ((size_t)first + slot++);
    candidate[0] = x + lane;
    candidate[1] = y;
    candidate[2] = as_int(row[lane]);
  }
}
