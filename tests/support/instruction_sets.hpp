// Runs a check once on every instruction set that the binary was compiled for and this CPU supports,
// with Highway's dispatch forced to it, each run traced with the set's name.
#pragma once

#include <cstdint>

#include <gtest/gtest.h>
#include <hwy/targets.h>

namespace kazeslam::test {

template <typename Check>
void on_every_instruction_set(const Check& check) {
  for (const int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    check(hwy::TargetName(target));
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace kazeslam::test
