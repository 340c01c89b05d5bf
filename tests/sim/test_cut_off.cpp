// When a dg-sim takes itself as cut off and exits to be started again (sim::CutOff).
#include <gtest/gtest.h>

#include "sim/cut_off.hpp"

namespace dg::sim {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

TEST(SimCutOff, DronesJoinedWithNoPlanForTheWindowAreCutOffAndAPlanEndsIt) {
  CutOff silent(10.0), planned(10.0);
  for (std::int64_t t = 0; t <= 10 * kS; t += kS / 5) {
    silent.update(t, true, false);
    planned.update(t, true, t >= 2 * kS);
  }
  EXPECT_TRUE(silent.why(10 * kS));
  EXPECT_FALSE(silent.why(9 * kS));
  EXPECT_FALSE(planned.why(10 * kS));
}

// dg-paas takes a drone never heard as gone after 5 s and assigns it no more: assigned once counts.
TEST(SimCutOff, ADroneAssignedOnceThatNeverJoinedHereIsCutOff) {
  CutOff missed(10.0), joined(10.0);
  missed.on_assigned(3);
  joined.on_assigned(3);
  joined.on_join(3);
  for (std::int64_t t = 0; t <= 10 * kS; t += kS / 5) {
    missed.update(t, false, false);
    joined.update(t, true, true);
  }
  ASSERT_TRUE(missed.why(10 * kS));
  EXPECT_EQ(*missed.why(10 * kS), "drones dg-paas assigned never joined here");
  EXPECT_FALSE(joined.why(10 * kS));
}

}  // namespace
}  // namespace dg::sim
