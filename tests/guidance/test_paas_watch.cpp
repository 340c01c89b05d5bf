// When dg-guidance takes itself as cut off from dg-paas and exits to be started again.
#include <gtest/gtest.h>

#include "guidance/paas_watch.hpp"

namespace dg::guidance {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

// The secured run it is for: the agents' plans arrive, dg-paas's writer never matches.
TEST(PaasWatch, AgentsHeardAndNoPaasMatchedFor5sIsCutOff) {
  PaasWatch watch(5.0);
  for (std::int64_t t = 0; t <= 10 * kS; t += kS / 5) {
    watch.update(t, t > 2 * kS ? 100 : 0, 0, false);  // the agents' first plans at 2.2 s
    EXPECT_EQ(watch.cut_off(t), t >= 7 * kS + kS / 5) << "at " << t * 1e-9 << " s";
  }
}

TEST(PaasWatch, AMatchedPaasOrAnAssignmentIsWaitedForAsLongAsItTakes) {
  PaasWatch matched(5.0), assigned(5.0), unheard(5.0);
  for (std::int64_t t = 0; t <= 60 * kS; t += kS / 5) {
    matched.update(t, 100, 1, false);  // dg-paas waits for a shape
    assigned.update(t, 100, 0, true);  // dg-paas stalled or died after its assignment
    unheard.update(t, 0, 0, false);    // no agent is up yet
  }
  EXPECT_FALSE(matched.cut_off(60 * kS));
  EXPECT_FALSE(assigned.cut_off(60 * kS));
  EXPECT_FALSE(unheard.cut_off(60 * kS));
}

// The window counts from the last time dg-paas was matched, not from the first plan heard.
TEST(PaasWatch, APaasMatchedAWhileStartsTheWindowAgain) {
  PaasWatch watch(5.0);
  watch.update(0, 100, 0, false);
  watch.update(4 * kS, 100, 1, false);
  watch.update(5 * kS, 100, 0, false);
  EXPECT_FALSE(watch.cut_off(9 * kS));
  watch.update(10 * kS, 100, 0, false);
  EXPECT_TRUE(watch.cut_off(10 * kS));
}

}  // namespace
}  // namespace dg::guidance
