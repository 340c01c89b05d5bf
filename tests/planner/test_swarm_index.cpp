#include "planner/swarm_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "planner/agent.hpp"
#include "planner/agent_planner.hpp"
#include "support.hpp"
#include "util/clock.hpp"

namespace dg::planner {
namespace {

using test::at;

// A random plan of 1 to 3 quintic pieces around the square [-20, 20]^2, up to about 3 m/s, curving,
// starting up to 2 s before `now` or 1 s after; every fifth one with a jump between its pieces (a
// received plan is not trusted to be continuous).
traj::Trajectory random_plan(std::mt19937& rng, std::int64_t now) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int pieces = 1 + static_cast<int>(rng() % 3);
  const bool jumps = rng() % 5 == 0;
  Eigen::VectorXd d(pieces);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6 * pieces, 3);
  Eigen::Vector3d p(20.0 * u(rng), 20.0 * u(rng), 1.5 + 0.5 * u(rng));
  for (int i = 0; i < pieces; ++i) {
    d(i) = 0.6 + 0.8 * (u(rng) + 1.0);
    c.row(6 * i) = p.transpose();
    c.row(6 * i + 1) = Eigen::RowVector3d(2.0 * u(rng), 2.0 * u(rng), 0.2 * u(rng));
    c.row(6 * i + 2) = Eigen::RowVector3d(u(rng), u(rng), 0.0);
    c.row(6 * i + 3) = Eigen::RowVector3d(0.3 * u(rng), 0.3 * u(rng), 0.0);
    p = (c.middleRows<6>(6 * i).transpose() * traj::basis(d(i), 0));
    if (jumps) p += Eigen::Vector3d(0.4 * u(rng), 0.4 * u(rng), 0.0);
  }
  return traj::Trajectory(now + static_cast<std::int64_t>(1.5e9 * u(rng) - 0.5e9), d, c);
}

std::vector<traj::Trajectory> random_swarm(std::mt19937& rng, std::int64_t now, int n) {
  std::vector<traj::Trajectory> plans;
  for (int i = 0; i < n; ++i) plans.push_back(random_plan(rng, now));
  return plans;
}

bool contains(const std::vector<int>& ids, int id) { return std::binary_search(ids.begin(), ids.end(), id); }

// A point query finds every plan within reach at that instant, as brute force over all of them does,
// leaves out the one asked to, in id order, and rules most of the swarm out: an index, not a list.
TEST(SwarmIndex, PointQueriesFindWhatBruteForceFinds) {
  std::mt19937 rng(11);
  const std::int64_t now = at(100.0);
  const std::vector<traj::Trajectory> plans = random_swarm(rng, now, 300);
  const SwarmIndex index(plans, now);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<int> near;
  std::size_t found = 0, candidates = 0;
  for (int q = 0; q < 3000; ++q) {
    const Eigen::Vector2d p(22.0 * u(rng), 22.0 * u(rng));
    const double reach = q % 2 ? 0.05 : 0.6;
    const std::int64_t t = now + static_cast<std::int64_t>(3.5e9 * (u(rng) + 1.0));
    const int self = static_cast<int>(rng() % plans.size());
    index.near(p, reach, t, self, near);
    ASSERT_TRUE(std::is_sorted(near.begin(), near.end()));
    ASSERT_FALSE(contains(near, self));
    candidates += near.size();
    for (int j = 0; j < static_cast<int>(plans.size()); ++j) {
      if (j == self) continue;
      const traj::Trajectory& x = plans[std::size_t(j)];
      if ((motion(x, x.local_time(t)).p.head<2>() - p).norm() > reach) continue;
      ++found;
      ASSERT_TRUE(contains(near, j)) << "query " << q << ": plan " << j << " is in reach";
    }
  }
  EXPECT_GT(found, 100u) << "the queries must meet plans: not a test";
  EXPECT_LT(static_cast<double>(candidates) / 3000.0, 0.02 * plans.size()) << "the grid rules most plans out";
}

// A plan query finds every plan that comes within reach of it at the same instant over the span, and
// the host's conflict check finds every pair plans_conflict finds over them all.
TEST(SwarmIndex, PlanQueriesFindWhatBruteForceFinds) {
  std::mt19937 rng(12);
  const std::int64_t now = at(50.0);
  const std::vector<traj::Trajectory> plans = random_swarm(rng, now, 200);
  const SwarmIndex index(plans, now);
  PlannerParams p;
  p.r_a = 0.2;
  p.downwash = 2.0;
  p.check_dt = 0.01;
  std::vector<int> near;
  std::size_t pairs = 0, conflicts = 0;
  for (int self = 0; self < static_cast<int>(plans.size()); ++self) {
    const traj::Trajectory& q = plans[std::size_t(self)];
    const std::int64_t from = now + util::to_ns(0.1), to = from + util::to_ns(1.5);
    index.near(q, 0.3, from, to, self, near);
    for (int j = 0; j < static_cast<int>(plans.size()); ++j) {
      if (j == self) continue;
      const traj::Trajectory& x = plans[std::size_t(j)];
      bool meets = false;
      for (std::int64_t t = from; t <= to && !meets; t += 5'000'000)
        meets = (motion(q, q.local_time(t)).p - motion(x, x.local_time(t)).p).head<2>().norm() <= 0.3;
      pairs += meets;
      ASSERT_TRUE(!meets || contains(near, j)) << "plans " << self << " and " << j << " meet";
    }
    index.near(q, 2.0 * p.r_a, std::min(now, index.first_end_ns()), std::max(now, index.last_end_ns()), self, near);
    for (int j = 0; j < static_cast<int>(plans.size()); ++j) {
      if (j == self || !plans_conflict(plans[std::size_t(j)], q, now, p)) continue;
      ++conflicts;
      ASSERT_TRUE(contains(near, j)) << "plans " << j << " and " << self << " conflict";
    }
  }
  EXPECT_GT(pairs, 20u) << "not a test";
  EXPECT_GT(conflicts, 20u) << "not a test";
}

// A replaced plan is found where it is now, not where it was; an empty one is gone; a time outside
// the covered span gets every plan, and cover() moves the span on without losing any.
TEST(SwarmIndex, FollowsChangesAndTheSpan) {
  const std::int64_t now = at(10.0);
  const auto hover = [](std::int64_t t0, double x) {
    return brake_trajectory({Eigen::Vector3d(x, 0.0, 1.5), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, 1.0, t0);
  };
  SwarmIndex index(now);
  index.set(3, hover(now, 0.0));
  index.set(5, hover(now, 10.0));
  std::vector<int> near;
  index.near(Eigen::Vector2d(0.0, 0.0), 0.5, now, -1, near);
  EXPECT_EQ(near, std::vector<int>{3});
  index.set(3, hover(now, 20.0));
  index.near(Eigen::Vector2d(0.0, 0.0), 0.5, now, -1, near);
  EXPECT_TRUE(near.empty());
  index.near(Eigen::Vector2d(20.0, 0.0), 0.5, now, -1, near);
  EXPECT_EQ(near, std::vector<int>{3});
  index.set(3, traj::Trajectory());
  index.near(Eigen::Vector2d(20.0, 0.0), 0.5, now, -1, near);
  EXPECT_TRUE(near.empty());
  EXPECT_EQ(index.plans().size(), 1u);

  index.near(Eigen::Vector2d(0.0, 0.0), 0.5, at(70.0), -1, near);
  EXPECT_EQ(near, std::vector<int>{5}) << "past the span: every plan";
  index.cover(at(70.0));
  index.near(Eigen::Vector2d(0.0, 0.0), 0.5, at(70.0), -1, near);
  EXPECT_TRUE(near.empty()) << "covered again: the grid";
  index.near(Eigen::Vector2d(10.0, 0.0), 0.5, at(70.0), -1, near);
  EXPECT_EQ(near, std::vector<int>{5});
}

// The planner with the index against the planner over every plan (an index whose span lies far
// ahead, so that each of its queries gets every plan): on random crowded swarms the very same plan,
// bit for bit, with a fraction of the swarm term's work.
TEST(SwarmIndex, PlannerResultIdenticalWithAndWithoutTheIndex) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const PlannerParams params = test::planner_params();
  std::uint64_t with = 0, without = 0;
  int swarm_active = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const std::int64_t now = at(20.0 + trial);
    std::vector<traj::Trajectory> plans;
    // Cruisers along +x at 1.5 m/s on a 1 m lattice around the drone, jittered, some crossing it.
    for (int i = -6; i <= 6; ++i)
      for (int k = -6; k <= 6; ++k) {
        if (i == 0 && k == 0) continue;
        Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
        c.row(0) = Eigen::RowVector3d(i + 0.25 * u(rng), k + 0.25 * u(rng), 1.0 + 0.1 * u(rng));
        c.row(1) = Eigen::RowVector3d(1.5 + 0.3 * u(rng), 0.3 * u(rng), 0.0);
        plans.emplace_back(now, Eigen::VectorXd::Constant(1, 2.0 + u(rng)), c);
      }
    const SwarmIndex index(plans, now), every(plans, at(1000.0));
    const SlotFunction slot = test::line_slot({0, 0, 1}, {1.5, 0, 0});
    PlanInput input{now, State{{0, 0, 1}, {1.5, 0, 0}, {0, 0, 0}}, slot, &index, {}, {}, -1};
    AgentPlanner a(params), b(params);
    const PlanResult r = a.replan(input);
    input.others = &every;
    const PlanResult s = b.replan(input);
    ASSERT_EQ(r.status, s.status) << "trial " << trial;
    ASSERT_EQ(r.iterations, s.iterations) << "trial " << trial;
    ASSERT_EQ(r.trajectory.durations(), s.trajectory.durations()) << "trial " << trial;
    ASSERT_EQ(r.trajectory.coeffs(), s.trajectory.coeffs()) << "trial " << trial;
    EXPECT_EQ(r.clearance.obstacle, s.clearance.obstacle);
    EXPECT_EQ(r.clearance.agents < 2.0 * params.r_a, s.clearance.agents < 2.0 * params.r_a);
    with += r.swarm_evaluations;
    without += s.swarm_evaluations;
    // The swarm term shaped this plan: without it the solve goes elsewhere.
    PlanInput alone = input;
    alone.others = nullptr;
    swarm_active += AgentPlanner(params).replan(alone).trajectory.coeffs() != r.trajectory.coeffs();
  }
  EXPECT_GE(swarm_active, 3) << "the others must matter: not a test";
  EXPECT_LT(static_cast<double>(with), 0.1 * static_cast<double>(without)) << with << " against " << without;
}

}  // namespace
}  // namespace dg::planner
