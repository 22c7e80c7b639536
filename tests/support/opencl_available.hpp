// Whether this machine has an OpenCL device, and the skip every OpenCL test starts with.
#pragma once

#include <gtest/gtest.h>

#include "scalespace/opencl_context.hpp"

namespace kazeslam::test {

inline bool have_opencl() {
  static const bool available = !scalespace::opencl::list_devices().empty();
  return available;
}

}  // namespace kazeslam::test

#define KAZESLAM_SKIP_WITHOUT_OPENCL() \
  if (!::kazeslam::test::have_opencl()) GTEST_SKIP() << "skipped: no OpenCL platform"
