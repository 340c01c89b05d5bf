#include "planner/replan_queue.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace dg::planner {
namespace {

std::vector<int> drain(ReplanQueue& q) {
  std::vector<int> order;
  while (const auto id = q.next()) order.push_back(*id);
  return order;
}

TEST(ReplanQueue, EveryDroneOncePerCycleInOrder) {
  ReplanQueue q;
  EXPECT_FALSE(q.next());
  q.start_cycle({0, 1, 2, 3, 4});
  EXPECT_EQ(drain(q), (std::vector<int>{0, 1, 2, 3, 4}));
  q.start_cycle({0, 1, 2, 3, 4});
  EXPECT_EQ(drain(q), (std::vector<int>{0, 1, 2, 3, 4}));
}

// Drone 4, on another host, brakes while this host is still replanning drone 1; drone 0, behind it,
// planned already this cycle: it must replan next, not after drones 2 and 3, nor at the next cycle.
TEST(ReplanQueue, ADroneCrossedByAReceivedPlanReplansBeforeTheRestOfTheCycle) {
  ReplanQueue q;
  q.start_cycle({0, 1, 2, 3, 4});
  EXPECT_EQ(q.next(), 0);
  EXPECT_EQ(q.next(), 1);
  q.crossed_by_received(0);
  q.crossed_by_received(3);  // still due: sooner, but not twice
  EXPECT_EQ(drain(q), (std::vector<int>{0, 3, 2, 4}));
}

// Drone 1's new plan crosses drone 0's (planned already) and drone 3's (still due): drone 0 answers
// after the cycle's due drones, against all their new plans; drone 3 only in its due place.
TEST(ReplanQueue, ADroneCrossedByAHostedPlanReplansAfterTheCyclesDueDrones) {
  ReplanQueue q;
  q.start_cycle({0, 1, 2, 3});
  EXPECT_EQ(q.next(), 0);
  EXPECT_EQ(q.next(), 1);
  q.crossed_by_hosted(0);
  q.crossed_by_hosted(3);
  q.crossed_by_hosted(0);  // pending already
  EXPECT_EQ(drain(q), (std::vector<int>{2, 3, 0}));
}

TEST(ReplanQueue, ConflictsBetweenCyclesReplanAtOnce) {
  ReplanQueue q;
  q.start_cycle({0, 1});
  drain(q);
  q.crossed_by_received(1);
  q.crossed_by_received(1);  // pending already
  EXPECT_EQ(drain(q), (std::vector<int>{1}));
}

// Two drones whose brakes cross each other must not starve the rest of the host.
TEST(ReplanQueue, ExtraReplansAreBoundedPerCycle) {
  ReplanQueue q;
  q.start_cycle({0, 1, 2});
  EXPECT_EQ(q.next(), 0);
  int replans_of_0 = 1;
  for (int k = 0; k < 10; ++k) {
    q.crossed_by_received(0);
    if (const auto id = q.next(); id == 0) ++replans_of_0;
  }
  EXPECT_EQ(replans_of_0, 1 + kMaxConflictReplans);
  q.start_cycle({0, 1, 2});
  q.next();
  q.crossed_by_received(0);
  EXPECT_EQ(q.next(), 0);  // a new cycle allows them again

  q.start_cycle({0, 1, 2});
  q.next();
  int hosted_replans_of_0 = 1;
  for (int k = 0; k < 10; ++k) {
    q.crossed_by_hosted(0);
    for (int id : drain(q)) hosted_replans_of_0 += id == 0;
  }
  EXPECT_EQ(hosted_replans_of_0, 1 + kMaxConflictReplans);
}

}  // namespace
}  // namespace dg::planner
