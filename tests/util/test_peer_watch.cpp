// When a process takes itself as cut off from a peer it needs and exits to be started again.
#include <gtest/gtest.h>

#include "util/peer_watch.hpp"

namespace dg::util {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

// The secured run it is for: the agents' plans reach dg-guidance, dg-paas's writer never matches.
TEST(PeerWatch, AgentsHeardAndNoPaasMatchedFor5sIsCutOff) {
  PeerWatch watch(5.0);
  for (std::int64_t t = 0; t <= 10 * kS; t += kS / 5) {
    watch.update(t, t > 2 * kS, 0, false);  // the agents' first plans at 2.2 s
    EXPECT_EQ(watch.cut_off(t), t >= 7 * kS + kS / 5) << "at " << t * 1e-9 << " s";
  }
}

TEST(PeerWatch, AMatchedPaasOrAnAssignmentIsWaitedForAsLongAsItTakes) {
  PeerWatch matched(5.0), assigned(5.0), unheard(5.0);
  for (std::int64_t t = 0; t <= 60 * kS; t += kS / 5) {
    matched.update(t, true, 1, false);   // dg-paas waits for a shape
    assigned.update(t, true, 0, true);   // dg-paas stalled or died after its assignment
    unheard.update(t, false, 0, false);  // no agent is up yet
  }
  EXPECT_FALSE(matched.cut_off(60 * kS));
  EXPECT_FALSE(assigned.cut_off(60 * kS));
  EXPECT_FALSE(unheard.cut_off(60 * kS));
}

// The window counts from the last time dg-paas was matched, not from the first plan heard.
TEST(PeerWatch, APaasMatchedAWhileStartsTheWindowAgain) {
  PeerWatch watch(5.0);
  watch.update(0, true, 0, false);
  watch.update(4 * kS, true, 1, false);
  watch.update(5 * kS, true, 0, false);
  EXPECT_FALSE(watch.cut_off(9 * kS));
  watch.update(10 * kS, true, 0, false);
  EXPECT_TRUE(watch.cut_off(10 * kS));
}

}  // namespace
}  // namespace dg::util
