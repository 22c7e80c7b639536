// Work regression checks: how many times fewer instructions a candidate executes than its baseline,
// counted by callgrind, against a committed floor. They complement the timing checks of ratio_harness.hpp,
// which see everything that makes code slower but whose ratios drift by 20-45% with the load of a shared
// host, so that on most machine kinds they can only catch a slowdown of 50% or 300%. Instruction counts
// do not drift: callgrind runs the program on a synthetic CPU (on every x86-64 host with AVX2 the same
// Haswell, to which the cpu backend and OpenCV dispatch AVX2 code) and counts what it executes, so one
// binary gives the same counts whatever else the host runs, and a floor a little below the ratio catches
// 30% more work on any host. What they cannot see is code that gets slower without executing more
// instructions (cache misses, a longer dependency chain, lost parallelism): that is left to the timing
// checks.
//
// ctest runs these tests under `valgrind --tool=callgrind --callgrind-out-file=F` with
// KAZESLAM_CALLGRIND_OUT=F (tests/perf/CMakeLists.txt). Each count is a dump requested from the program
// (callgrind writes the n-th to F.n), which the test then reads back. Outside callgrind they skip.
//
// KAZESLAM_PERF_INJECT_SLOWDOWN=f adds to the candidate's count that of a loop executing f times as many
// instructions, counted as well, and runs only the checks whose floor is committed to catch f, as the
// timing checks do, so that perf.injected_work_30_is_caught shows that each floor catches 30% more work.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <valgrind/callgrind.h>

#include "perf/ratio_harness.hpp"

namespace kazeslam::test {

// What the counts depend on besides the binary: the instruction sets of callgrind's CPU, which the cpu
// backend and OpenCV dispatch to. The host's own CPU does not matter. (It names the CPU's, not what the
// cpu backend dispatches to, so that a build that stopped dispatching to AVX2 fails on its count rather
// than skipping as another machine.)
inline std::string work_machine() {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx512f")) return "callgrind, x86-64 with AVX-512";
  if (__builtin_cpu_supports("avx2")) return "callgrind, x86-64 with AVX2";
  return "callgrind, x86-64 without AVX2";
#else
  return "callgrind, not x86-64";
#endif
}

// One committed ratio of instruction counts.
struct WorkCheck {
  std::string name;                  // "cpu detect vs OpenCV AKAZE"
  std::vector<MachineFloor> floors;  // by work_machine()
  int rounds = 1;                    // calls counted per side, after one uncounted call each
};

// The instructions in callgrind's dump `path`, which the client request labelled `label` wrote.
inline std::uint64_t dumped_instructions(const std::filesystem::path& path, const std::string& label) {
  std::ifstream dump(path);
  if (!dump) throw std::runtime_error("callgrind wrote no dump " + path.string() + " for " + label);
  bool labelled = false;
  for (std::string line; std::getline(dump, line);) {
    if (line == "desc: Trigger: Client Request: " + label) labelled = true;
    if (line.rfind("totals: ", 0) != 0) continue;
    if (!labelled) throw std::runtime_error(path.string() + " is not the dump of " + label);
    std::istringstream totals(line.substr(8));
    std::uint64_t instructions = 0;
    if (!(totals >> instructions)) throw std::runtime_error(path.string() + ": unreadable totals line '" + line + "'");
    return instructions;
  }
  throw std::runtime_error(path.string() + " has no totals line (dump of " + label + ")");
}

// Where callgrind will write the next dump of this process, removed so that a dump not written cannot be
// read from an earlier run.
inline std::filesystem::path next_dump_path() {
  static int dumps = 0;  // callgrind numbers the dumps of a process from 1
  const char* out = std::getenv("KAZESLAM_CALLGRIND_OUT");
  if (out == nullptr || *out == '\0') {
    throw std::runtime_error("KAZESLAM_CALLGRIND_OUT is unset: it must name callgrind's --callgrind-out-file");
  }
  const std::filesystem::path dump = std::string(out) + "." + std::to_string(++dumps);
  std::filesystem::remove(dump);
  return dump;
}

// The instructions that `work` executes, counted by callgrind.
template <typename Work>
std::uint64_t counted_instructions(Work&& work, const std::string& label) {
  const std::filesystem::path dump = next_dump_path();
  CALLGRIND_ZERO_STATS;
  work();
  CALLGRIND_DUMP_STATS_AT(label.c_str());
  return dumped_instructions(dump, label);
}

// About `iterations` times the same two instructions, which the compiler can neither drop nor fold.
inline void spin_instructions(std::uint64_t iterations) {
  std::uint64_t sum = 0;
  for (std::uint64_t i = 0; i < iterations; ++i) {
    sum += i;
    asm volatile("" : "+r"(sum));
  }
}

// `fraction` times `instructions` more, executed and counted.
inline std::uint64_t injected_instructions(double fraction, std::uint64_t instructions) {
  constexpr std::uint64_t kCalibration = 1 << 20;
  const double per_iteration =
      static_cast<double>(counted_instructions([] { spin_instructions(kCalibration); }, "calibration")) /
      static_cast<double>(kCalibration);
  const auto iterations = static_cast<std::uint64_t>(fraction * static_cast<double>(instructions) / per_iteration);
  return counted_instructions([&] { spin_instructions(iterations); }, "injected");
}

// Counts both sides, prints the ratio's line and fails the test when it is below the floor.
template <typename Candidate, typename Baseline>
void expect_work_ratio_at_least_floor(const WorkCheck& check, Candidate&& candidate, Baseline&& baseline) {
  if (!RUNNING_ON_VALGRIND) {
    GTEST_SKIP() << check.name << ": counts instructions only under callgrind (ctest -L perf runs it so)";
  }
  if (check.rounds < 1) throw std::invalid_argument(check.name + ": rounds = " + std::to_string(check.rounds));
  const std::string machine = work_machine();
  const FloorHere floor = floor_for(check.floors, {machine});
  if (!floor.measured_here) {
    GTEST_SKIP() << check.name << ": no floor for " << machine
                 << " (the counts depend on the instruction set the code dispatches to)";
  }
  if (const std::string why = injection_skip_reason(check.name, floor, machine); !why.empty()) GTEST_SKIP() << why;

  const auto rounds = [&](auto& work) {
    return [&] {
      for (int round = 0; round < check.rounds; ++round) work();
    };
  };
  candidate();  // plans, buffers, lazy initialisation
  baseline();
  std::uint64_t candidate_count = counted_instructions(rounds(candidate), "candidate");
  const std::uint64_t baseline_count = counted_instructions(rounds(baseline), "baseline");
  const double slowdown = injected_slowdown();
  if (slowdown > 0.0) candidate_count += injected_instructions(slowdown, candidate_count);

  const double ratio = static_cast<double>(baseline_count) / static_cast<double>(candidate_count);
  std::ostringstream line;
  line << std::fixed << std::setprecision(3) << check.name << ": " << ratio << "x fewer instructions (floor "
       << floor.committed.floor << "x on " << machine << ", candidate " << std::setprecision(2)
       << static_cast<double>(candidate_count) / check.rounds / 1e6 << " M, baseline "
       << static_cast<double>(baseline_count) / check.rounds / 1e6 << " M instructions a call, " << check.rounds
       << (check.rounds == 1 ? " call" : " calls") << " each";
  if (slowdown > 0.0) line << ", candidate given " << std::setprecision(0) << 100.0 * slowdown << "% more on purpose";
  line << ")";
  std::cout << line.str() << std::endl;
  EXPECT_GE(ratio, floor.committed.floor) << "work regression: " << line.str();
}

}  // namespace kazeslam::test
