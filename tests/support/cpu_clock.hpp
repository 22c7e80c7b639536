// CPU-time clocks for the tests that measure work rather than wall time: the perf ratios and the check
// that a one-thread detector keeps to its thread.
#pragma once

#include <time.h>

namespace kazeslam::test {

// What a time counts.
enum class TimeBase {
  // The CPU time of every thread of the process: the time the scheduler gives to other jobs does not
  // count (on a busy 2-core machine a 3 ms run takes 3 or 7 ms of wall time, depending on whether it
  // was preempted), and work moved to more threads counts in full, so the ratio does not depend on the
  // thread count.
  ProcessCpu,
  // The CPU time of the calling thread alone: how much work a schedule leaves on the thread that runs it,
  // such as the tracker's thread in the pipelined schedule, whatever the other threads and jobs do.
  CallerThreadCpu,
};

// Milliseconds on the clock of the time base, from an arbitrary origin.
inline double now_ms(TimeBase time) {
  timespec now{};
  clock_gettime(time == TimeBase::ProcessCpu ? CLOCK_PROCESS_CPUTIME_ID : CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
}

}  // namespace kazeslam::test
