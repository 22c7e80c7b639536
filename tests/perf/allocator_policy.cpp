// The timing tests run under the allocator policy of the kazeslam program (kazeslam/slam/allocator.hpp),
// set before any test: otherwise glibc's thresholds follow the sizes freed earlier in the process, and
// a ratio would move with what ran before it (the filter's by 12% when the covariance stopped being
// reallocated as features were added).
#include "kazeslam/slam/allocator.hpp"

namespace {

const bool kFreedMemoryKept = [] {
  kazeslam::slam::keep_freed_memory_in_process();
  return true;
}();

}  // namespace
