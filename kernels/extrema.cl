// The Newton step to the peak of the quadratic fitted by central differences to the 3x3 neighbourhood
// of row[0] (up and down: the same column in the rows above and below), (0, 0) where the fit is
// degenerate: stages::subpixel_offset.
float2 subpixel_offset(__global const float* up, __global const float* row, __global const float* down) {
  const float gx = 0.5f * (row[1] - row[-1]);
  const float gy = 0.5f * (down[0] - up[0]);
  const float hxx = row[1] + row[-1] - 2.0f * row[0];
  const float hyy = down[0] + up[0] - 2.0f * row[0];
  const float hxy = 0.25f * (down[1] + up[-1] - up[1] - down[-1]);
  const float determinant = hxx * hyy - hxy * hxy;
  if (determinant == 0.0f) return (float2)(0.0f, 0.0f);
  return (float2)((-gx * hyy + gy * hxy) / determinant, (-gy * hxx + gx * hxy) / determinant);
}

// Candidate keypoints: the response maxima above the threshold, strictly above their 8 neighbours,
// inside the level's border, appended to the level's slice of the candidate buffer through an atomic
// counter so that only they go back to the host (in arbitrary order: the host sorts them).
// A candidate is (x, y, response, dx, dy), the bits of kazeslam::scalespace::Candidate, with the
// sub-pixel offset of stages::subpixel_offset fitted to the 3x3 neighbourhood the test loaded; the level's
// counter is `counter`, its slice of `candidates` holds `capacity` of them.
// candidates_at tests the lanes from column x of row y, given that row's pixel x and the same column of
// the rows above and below (their margins readable).
INLINE void candidates_at(__global const float* up, __global const float* row, __global const float* down, int x,
                          int y, int width, int border, float threshold, __global uint* counter,
                          __global int* candidates, uint capacity) {
  const floatv v = load(row);
  // Strictly above each neighbour is strictly above their maximum (the responses are finite): 7 maxima
  // and one comparison instead of 8 comparisons and the masks that join them.
  const floatv neighbours = max(max(max(load(up - 1), load(up)), max(load(up + 1), load(row - 1))),
                                max(max(load(row + 1), load(down - 1)), max(load(down), load(down + 1))));
  const intv found = x + LANES < width - border && v > threshold && v > neighbours;
  if (!any(found)) return;
  // One atomic per work-item rather than per candidate.
  const int* lanes = (const int*)&found;
  uint count = 0;
  for (int lane = 0; lane < VECTOR_WIDTH; ++lane) count += lanes[lane] != 0;
  uint slot = atomic_add(counter, count);
  for (int lane = 0; lane < VECTOR_WIDTH && slot < capacity; ++lane) {
    if (!lanes[lane]) continue;
    __global int* candidate = candidates + 5 * (size_t)slot++;
    const float2 offset = subpixel_offset(up + lane, row + lane, down + lane);
    candidate[0] = x + lane;
    candidate[1] = y;
    candidate[2] = as_int(row[lane]);
    candidate[3] = as_int(offset.x);
    candidate[4] = as_int(offset.y);
  }
}

// Work-item (i, j) tests the lanes from column border + i * VECTOR_WIDTH of row border + j; the level's
// counter is counters[level], its slice starts at candidate `first`.
__kernel void find_candidates(__global const float* response, layout_t g, int border, float threshold,
                              __global uint* counters, int level, __global int* candidates, int first,
                              uint capacity) {
  const int x = border + get_global_id(0) * VECTOR_WIDTH;
  const int y = border + get_global_id(1);
  if (x >= g.x - border || y >= g.y - border) return;
  __global const float* row = response + pixel_offset(g, x, y);
  candidates_at(row - g.z, row, row + g.z, x, y, g.x, border, threshold, counters + level,
                candidates + 5 * (size_t)first, capacity);
}
