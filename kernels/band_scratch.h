// The scratch rows of the band kernels (`*_in_bands`): how many rows of the level's pitch each band
// works in and where its rings lie among them. The one description of these layouts: the kernels lay
// their rings out by it (it is embedded after common.cl) and the host allocates by it
// (src/scalespace/opencl_backend.cpp includes it), so that the two cannot disagree.
// Written in the C that is both OpenCL C 1.2 and C++.
#ifndef KAZESLAM_KERNELS_BAND_SCRATCH_H
#define KAZESLAM_KERNELS_BAND_SCRATCH_H

// OpenCL C compilers define the language's version, the device's or both (clang only the first).
#if defined(__OPENCL_C_VERSION__) || defined(__OPENCL_VERSION__)
#define BAND_SCRATCH_IN_OPENCL_C
#endif

#ifdef BAND_SCRATCH_IN_OPENCL_C
#define BAND_SCRATCH_FUNCTION INLINE
#else
#define BAND_SCRATCH_FUNCTION constexpr inline
namespace kazeslam::scalespace::opencl {
#endif

// gaussian_in_bands: the row of the vertical pass.
BAND_SCRATCH_FUNCTION int gaussian_scratch_rows(void) { return 1; }

// gradient_magnitude_in_bands: the row of the vertical pass, then a ring of three Gaussian rows.
BAND_SCRATCH_FUNCTION int gradient_scratch_rows(void) { return 4; }

// smooth_and_diffuse_in_bands, with `steps` FED steps: a ring of three rows for each step but the last
// (which writes the result), from row 0; the conductivities of steps + 2 rows; three smoothed rows
// beyond the band; the row of the Gaussian's vertical pass.
BAND_SCRATCH_FUNCTION int fed_conductivity_rows(int steps) { return steps + 2; }
BAND_SCRATCH_FUNCTION int fed_conductivity_first_row(int steps) { return 3 * (steps - 1); }
BAND_SCRATCH_FUNCTION int fed_smoothed_first_row(int steps) {
  return fed_conductivity_first_row(steps) + fed_conductivity_rows(steps);
}
BAND_SCRATCH_FUNCTION int fed_vertical_row(int steps) { return fed_smoothed_first_row(steps) + 3; }
BAND_SCRATCH_FUNCTION int fed_scratch_rows(int steps) { return fed_vertical_row(steps) + 1; }

// hessian_in_bands: the vertical passes of Lxx, Lyy and Lxy of one row, then the response row above the
// band and the one below it.
BAND_SCRATCH_FUNCTION int hessian_above_row(void) { return 3; }
BAND_SCRATCH_FUNCTION int hessian_scratch_rows(void) { return hessian_above_row() + 2; }

#ifndef BAND_SCRATCH_IN_OPENCL_C
}  // namespace kazeslam::scalespace::opencl
#endif
#undef BAND_SCRATCH_FUNCTION
#undef BAND_SCRATCH_IN_OPENCL_C

#endif
