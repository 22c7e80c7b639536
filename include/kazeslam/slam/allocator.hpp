// The process's allocator policy that the filter's speed depends on.
#pragma once

namespace kazeslam::slam {

// Keeps freed memory in the process: on glibc a fixed mapping threshold of 32 MiB and a trim threshold of
// 256 MiB. Each EKF update allocates temporaries of hundreds of kilobytes (P H^T and the gain: the state
// dimension x twice the measurements), and glibc by default serves blocks that large from fresh mappings
// or returns them to the system once freed, depending on the sizes freed earlier in the process, so that
// the same update's pages fault in again or not: with 50 features its CPU time moved by 12% with the
// allocation history alone (docs/performance.md). A process-wide setting, for programs to make at start:
// the kazeslam program, the filter benchmark and the timing tests do. Nothing elsewhere than on glibc.
void keep_freed_memory_in_process();

}  // namespace kazeslam::slam
