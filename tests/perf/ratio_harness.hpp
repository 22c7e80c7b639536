// Timing regression checks that hold on a noisy shared machine. A candidate and a baseline run in turn,
// round after round in one process, and the test compares how many times faster the candidate is,
// median(baseline) / median(candidate), with a committed floor. Whatever changes the speed of the whole
// machine (frequency scaling, a slower host) changes both sides and cancels in the ratio; CPU time leaves
// out the time the scheduler gives to other jobs; interleaving spreads what remains of their effect (on
// the caches and the memory bandwidth) over both sides; the medians ignore the rounds hit hardest.
//
// What does not cancel is the kind of machine: the cpu backend's vectors are twice as wide with AVX-512
// while OpenCV's and the reference's code gains less from it, and the CPUs this project has run on give
// ratios up to 2x apart (docs/performance.md, "Timing regression tests"). So each floor is committed per
// machine kind, the CPU's vendor, the instruction set the cpu backend dispatches to and the CPU model
// (or per vendor and instruction set, for floors measured before the model was recorded), with the
// slowdown it is shown to catch there: where a ratio drifts by more than 30% on its own, its floor can
// only catch a larger regression. A kind with no committed floor is held to the smallest of them: a
// looser check, which the output says.
//
// KAZESLAM_PERF_INJECT_SLOWDOWN=f slows every candidate run by the fraction f of its own duration, and
// runs only the checks whose floor here is committed to catch that slowdown, so that
// perf.injected_slowdown_*_is_caught can show that each floor catches what it claims on whatever
// machine runs it.
//
// Where the host's load moves a ratio by more than 30%, the work checks of work_harness.hpp, which count
// the same pairs' instructions, are what catches 30% more work.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "kazeslam/scalespace/backend.hpp"
#include "support/cpu_clock.hpp"

namespace kazeslam::test {

// The CPU as /proc/cpuinfo names it: its first value of `key` ("vendor_id", "cpu family", "model"), or
// `missing` where it has none. The first processor's lines are read once per process.
inline std::string cpuinfo_value(const std::string& key, const std::string& missing) {
  static const std::vector<std::string> first_processor = [] {
    std::vector<std::string> lines;
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);) {
      if (line.empty() && !lines.empty()) break;  // the blank line after the first processor's block
      lines.push_back(line);
    }
    return lines;
  }();
  for (const std::string& line : first_processor) {
    if (line.rfind(key, 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (line.find_first_not_of(" \t", key.size()) != colon) continue;  // "model" is also "model name"'s start
    if (colon + 2 <= line.size()) return line.substr(colon + 2);
    break;
  }
  return missing;
}

// "GenuineIntel AVX3", "AuthenticAMD AVX2": the CPU vendor and the instruction set the cpu backend
// dispatches to.
inline const std::string& machine_family() {
  static const std::string family = cpuinfo_value("vendor_id", "unknown-vendor") + " " + scalespace::cpu_simd_target();
  return family;
}

// "GenuineIntel AVX3 6/106": the family and the CPU's family/model numbers. Two hosts of one family can
// differ by more than a floor's margin: an Intel AVX3 host measured on 2026-12-14 ran OpenCV's AKAZE in
// 42-44 ms of CPU time and a 6/106 one on 2026-12-23 in 62-103 ms; the cpu backend against it measured
// 4.6-4.9x on the first and 6.7-8.1x on the second.
inline const std::string& machine_kind() {
  static const std::string kind =
      machine_family() + " " + cpuinfo_value("cpu family", "?") + "/" + cpuinfo_value("model", "?");
  return kind;
}

// A floor, the machines it was measured on and the slowdown it is shown to catch there (a fraction of
// the candidate's time: 0.3, 0.5 or 3, the slowdowns the perf.injected_* tests inject).
struct MachineFloor {
  // A machine_kind() ("GenuineIntel AVX3 6/106"), or a machine_family() ("AuthenticAMD AVX2") for the
  // floors measured before the model was recorded, which hold for every model of the family that has
  // no floor of its own.
  std::string machine;
  double floor;
  double catches = 0.3;
};

// The floor that holds on this machine: its kind's, else its family's, else the smallest committed
// (measured_here false).
struct FloorHere {
  MachineFloor committed;
  bool measured_here;
};

// The floor of the first of `machines` (most specific first) that has one, else the smallest committed.
inline FloorHere floor_for(const std::vector<MachineFloor>& floors, const std::vector<std::string>& machines) {
  if (floors.empty()) throw std::invalid_argument("a ratio check needs at least one floor");
  for (const std::string& machine : machines) {
    for (const MachineFloor& f : floors) {
      if (f.machine == machine) return {f, true};
    }
  }
  const auto smallest = std::min_element(floors.begin(), floors.end(),
                                         [](const MachineFloor& a, const MachineFloor& b) { return a.floor < b.floor; });
  return {*smallest, false};
}

inline FloorHere floor_here(const std::vector<MachineFloor>& floors) {
  return floor_for(floors, {machine_kind(), machine_family()});
}

// One committed ratio: what is compared, its floors and how long to measure it.
struct RatioCheck {
  std::string name;                 // "cpu detect vs OpenCV AKAZE"
  std::vector<MachineFloor> floors;  // the test fails when the measured ratio is below this machine's
  int rounds;                       // candidate-baseline pairs measured after the warm-up, at least 1
  TimeBase time = TimeBase::ProcessCpu;
  int warmup_rounds = 2;  // pairs run first and not counted: plans, buffers, caches, lazy initialisation
};

struct RatioMeasurement {
  double ratio;  // median baseline / median candidate: how many times faster the candidate is
  double candidate_median_ms;
  double baseline_median_ms;
};

// The fraction in KAZESLAM_PERF_INJECT_SLOWDOWN, 0 when it is unset. Throws std::invalid_argument for
// anything but a finite number >= 0, so that a typo cannot pass for a caught slowdown.
inline double injected_slowdown() {
  const char* text = std::getenv("KAZESLAM_PERF_INJECT_SLOWDOWN");
  if (text == nullptr || *text == '\0') return 0.0;
  char* end = nullptr;
  const double fraction = std::strtod(text, &end);
  if (*end != '\0' || !std::isfinite(fraction) || fraction < 0.0) {
    throw std::invalid_argument(std::string("KAZESLAM_PERF_INJECT_SLOWDOWN=") + text + " (expected a fraction >= 0)");
  }
  return fraction;
}

// The duration of one call in milliseconds, (1 + slowdown) times its own when slowdown > 0: the added
// time spins, so that it counts on either clock and is preempted like slower code would be. The compiler
// fences keep the call's memory effects between the two clock readings.
template <typename Work>
double timed_ms(Work& work, TimeBase time, double slowdown = 0.0) {
  const double start = now_ms(time);
  std::atomic_signal_fence(std::memory_order_seq_cst);
  work();
  std::atomic_signal_fence(std::memory_order_seq_cst);
  const double own_end = now_ms(time);
  const double slowed_end = start + (own_end - start) * (1.0 + slowdown);
  double end = own_end;
  while (end < slowed_end) end = now_ms(time);
  return end - start;
}

inline double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  if (values.size() % 2 == 1) return *middle;
  return 0.5 * (*middle + *std::max_element(values.begin(), middle));
}

// Runs candidate and baseline alternately, one call each per round, the warm-up rounds first.
template <typename Candidate, typename Baseline>
RatioMeasurement measure_ratio(const RatioCheck& check, Candidate& candidate, Baseline& baseline) {
  if (check.rounds < 1) throw std::invalid_argument(check.name + ": rounds = " + std::to_string(check.rounds));
  const double slowdown = injected_slowdown();
  for (int round = 0; round < check.warmup_rounds; ++round) {
    timed_ms(candidate, check.time, slowdown);
    timed_ms(baseline, check.time);
  }
  std::vector<double> candidate_ms, baseline_ms;
  for (int round = 0; round < check.rounds; ++round) {
    candidate_ms.push_back(timed_ms(candidate, check.time, slowdown));
    baseline_ms.push_back(timed_ms(baseline, check.time));
  }
  const double candidate_median = median(std::move(candidate_ms));
  const double baseline_median = median(std::move(baseline_ms));
  return {baseline_median / candidate_median, candidate_median, baseline_median};
}

inline const char* time_base_name(TimeBase time) {
  return time == TimeBase::ProcessCpu ? "CPU time" : "the calling thread's CPU time";
}

// "cpu detect vs OpenCV AKAZE: 3.61x (floor 3.10x on GenuineIntel AVX3 6/106, candidate median 12.40 ms,
// baseline 44.76 ms of CPU time, 31 rounds)"
inline std::string describe(const RatioCheck& check, const FloorHere& floor, const RatioMeasurement& measured) {
  std::ostringstream line;
  line << std::fixed << std::setprecision(2) << check.name << ": " << measured.ratio << "x (floor "
       << floor.committed.floor << "x ";
  if (!floor.measured_here) {
    line << "committed, the smallest: none for " << machine_kind();
  } else {
    line << "on " << floor.committed.machine;
    if (floor.committed.machine != machine_kind()) line << ", this machine " << machine_kind();
  }
  line << ", candidate median " << measured.candidate_median_ms << " ms, baseline " << measured.baseline_median_ms
       << " ms of " << time_base_name(check.time) << ", " << check.rounds << " rounds";
  if (const double slowdown = injected_slowdown(); slowdown > 0.0) {
    line << ", candidate slowed by " << std::setprecision(0) << 100.0 * slowdown << "% on purpose";
  }
  line << ")";
  return line.str();
}

// Why the check `name` does not run with the slowdown injected now, or "" where it runs: with a
// slowdown injected, a check runs only where its floor on `machine` is committed to catch that slowdown
// (the smallest floor, on a machine with none of its own, is committed to nothing).
inline std::string injection_skip_reason(const std::string& name, const FloorHere& floor, const std::string& machine) {
  const double slowdown = injected_slowdown();
  if (slowdown == 0.0) return "";
  std::ostringstream why;
  if (!floor.measured_here) {
    why << "no floor measured on " << machine << " for " << name << ": an injected slowdown shows nothing here";
  } else if (std::abs(slowdown - floor.committed.catches) > 1e-9) {
    why << name << ": its floor on " << machine << " is committed to catch a slowdown of " << floor.committed.catches
        << ", not " << slowdown;
  }
  return why.str();
}

// Measures the ratio, prints its line and fails the test when the ratio is below this machine's floor.
// With a slowdown injected it skips unless this machine's floor is committed to catch that slowdown.
template <typename Candidate, typename Baseline>
void expect_ratio_at_least_floor(const RatioCheck& check, Candidate&& candidate, Baseline&& baseline) {
  const FloorHere floor = floor_here(check.floors);
  if (const std::string why = injection_skip_reason(check.name, floor, machine_kind()); !why.empty()) {
    GTEST_SKIP() << why;
  }
  const RatioMeasurement measured = measure_ratio(check, candidate, baseline);
  const std::string line = describe(check, floor, measured);
  std::cout << line << std::endl;
  EXPECT_GE(measured.ratio, floor.committed.floor) << "timing regression: " << line;
}

}  // namespace kazeslam::test
