// The harness's choice of floor (tests/perf/ratio_harness.hpp): the machine kind's own, else its family's,
// else the smallest committed, which is how a CI machine of a kind never measured is held.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "kazeslam/scalespace/backend.hpp"
#include "perf/ratio_harness.hpp"

namespace kazeslam::test {
namespace {

TEST(RatioHarness, MachineKindIsTheFamilyAndTheCpuModel) {
  const std::string& family = machine_family();
  const std::string simd = scalespace::cpu_simd_target();
  ASSERT_GT(family.size(), simd.size() + 1);
  EXPECT_EQ(family.substr(family.size() - simd.size() - 1), " " + simd);
  const std::string& kind = machine_kind();
  ASSERT_EQ(kind.rfind(family + " ", 0), 0u) << kind;
  const std::string model = kind.substr(family.size() + 1);  // "6/106"; "?/?" without /proc/cpuinfo
  const std::size_t slash = model.find('/');
  ASSERT_NE(slash, std::string::npos) << kind;
  EXPECT_GT(slash, 0u) << kind;
  EXPECT_LT(slash + 1, model.size()) << kind;
}

TEST(RatioHarness, ThisMachinesKindGetsItsOwnFloor) {
  const FloorHere here = floor_here({{"no such machine", 1.0}, {machine_kind(), 2.0, 0.5}, {"another", 3.0}});
  EXPECT_TRUE(here.measured_here);
  EXPECT_EQ(here.committed.floor, 2.0);
  EXPECT_EQ(here.committed.catches, 0.5);
}

TEST(RatioHarness, ItsModelsFloorComesBeforeItsFamilys) {
  for (const auto& floors : {std::vector<MachineFloor>{{machine_family(), 1.0}, {machine_kind(), 2.0, 0.5}},
                             std::vector<MachineFloor>{{machine_kind(), 2.0, 0.5}, {machine_family(), 1.0}}}) {
    const FloorHere here = floor_here(floors);
    EXPECT_TRUE(here.measured_here);
    EXPECT_EQ(here.committed.floor, 2.0);
  }
}

TEST(RatioHarness, AModelWithoutAFloorGetsItsFamilys) {
  const FloorHere here = floor_here({{machine_family() + " 0/0", 3.0}, {machine_family(), 2.0, 0.5}, {"another", 1.0}});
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
