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

// Drone 4 brakes while its host is still replanning drone 1; drone 0, behind it, planned already
// this cycle: it must replan next, not after drones 2 and 3, nor at the next cycle.
TEST(ReplanQueue, ACrossedDroneReplansBeforeTheRestOfTheCycle) {
  ReplanQueue q;
  q.start_cycle({0, 1, 2, 3, 4});
  EXPECT_EQ(q.next(), 0);
  EXPECT_EQ(q.next(), 1);
  q.conflict(0);
  q.conflict(3);  // still due: sooner, but not twice
  EXPECT_EQ(drain(q), (std::vector<int>{0, 3, 2, 4}));
}

TEST(ReplanQueue, ConflictsBetweenCyclesReplanAtOnce) {
  ReplanQueue q;
  q.start_cycle({0, 1});
  drain(q);
  q.conflict(1);
  q.conflict(1);  // pending already
  EXPECT_EQ(drain(q), (std::vector<int>{1}));
}

// Two drones whose brakes cross each other must not starve the rest of the host.
TEST(ReplanQueue, ExtraReplansAreBoundedPerCycle) {
  ReplanQueue q;
  q.start_cycle({0, 1, 2});
  EXPECT_EQ(q.next(), 0);
  int replans_of_0 = 1;
  for (int k = 0; k < 10; ++k) {
    q.conflict(0);
    if (const auto id = q.next(); id == 0) ++replans_of_0;
  }
  EXPECT_EQ(replans_of_0, 1 + kMaxConflictReplans);
  q.start_cycle({0, 1, 2});
  q.next();
  q.conflict(0);
  EXPECT_EQ(q.next(), 0);  // a new cycle allows them again
}

}  // namespace
}  // namespace dg::planner
