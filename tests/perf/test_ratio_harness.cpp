// The harness's choice of floor (tests/perf/ratio_harness.hpp): the machine kind's own, else the smallest
// committed, which is how a CI machine of a kind never measured is held.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "kazeslam/scalespace/backend.hpp"
#include "perf/ratio_harness.hpp"

namespace kazeslam::test {
namespace {

TEST(RatioHarness, MachineKindIsTheVendorAndTheDispatchedInstructionSet) {
  const std::string& kind = machine_kind();
  const std::string simd = scalespace::cpu_simd_target();
  ASSERT_GT(kind.size(), simd.size() + 1);
  EXPECT_EQ(kind.substr(kind.size() - simd.size() - 1), " " + simd);
}

TEST(RatioHarness, ThisMachinesKindGetsItsOwnFloor) {
  const FloorHere here = floor_here({{"no such machine", 1.0}, {machine_kind(), 2.0, 0.5}, {"another", 3.0}});
  EXPECT_TRUE(here.measured_here);
  EXPECT_EQ(here.committed.floor, 2.0);
  EXPECT_EQ(here.committed.catches, 0.5);
}

TEST(RatioHarness, AKindWithNoFloorIsHeldToTheSmallest) {
  const FloorHere here = floor_here({{"machine a", 3.0}, {"machine b", 1.5, 0.5}, {"machine c", 2.0}});
  EXPECT_FALSE(here.measured_here);
  EXPECT_EQ(here.committed.floor, 1.5);
}

TEST(RatioHarness, ACheckNeedsAFloor) { EXPECT_THROW(floor_here({}), std::invalid_argument); }

}  // namespace
}  // namespace kazeslam::test
