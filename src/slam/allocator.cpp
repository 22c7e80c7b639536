// glibc's malloc thresholds (kazeslam/slam/allocator.hpp says why).
#include "kazeslam/slam/allocator.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace kazeslam::slam {

void keep_freed_memory_in_process() {
#if defined(__GLIBC__)
  // A fixed mapping threshold also stops glibc from moving it; a failed mallopt leaves the default.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace kazeslam::slam
