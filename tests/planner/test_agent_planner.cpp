#include "planner/agent_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support.hpp"

namespace dg::planner {
namespace {

using test::Agent;
using test::at;

const PlannerParams kParams = dg::planner::test::planner_params();  // what dg-agent flies unless configured otherwise

// An agent at rest at `start` with a default planner.
Agent agent(const Eigen::Vector3d& start, SlotFunction slot) {
  return Agent{AgentPlanner(kParams),
               State{start, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
               std::move(slot),
               {},
               {},
               {}};
}

// Dynamic limits along what was flown, within the check's tolerance.
void expect_within_limits(const Agent& a, double from, double to) {
  const PlannerParams& p = kParams;
  test::for_each_instant(from, to, [&](std::int64_t t) {
    const State s = a.state(t);
    ASSERT_LE(s.v.norm(), p.limit_tolerance * p.v_max);
    ASSERT_LE(s.a.norm(), p.limit_tolerance * p.a_max);
  });
}

double min_obstacle_distance(const Agent& a, const DistanceFunction& distance, double from, double to) {
  double best = INFINITY;
  test::for_each_instant(from, to, [&](std::int64_t t) { best = std::min(best, distance(a.state(t).p, nullptr)); });
  return best;
}

// A single agent, 1.5 m off its slot and at rest, catches a slot moving at 1.2 m/s and then flies on it.
TEST(AgentPlanner, TracksAMovingSlotInFreeSpace) {
  std::vector<Agent> agents{agent({0, 1.5, 1}, test::line_slot({0, 0, 1.2}, {1.2, 0, 0}))};
  test::fly(agents, {}, 0.0, 6.0);
  const Agent& a = agents[0];
  EXPECT_TRUE(std::all_of(a.statuses.begin(), a.statuses.end(), [](PlanStatus s) { return s == PlanStatus::Ok; }));
  for (double t : {4.0, 5.0, 6.0}) {
    const State s = a.state(at(t));
    const Motion slot = a.slot(at(t), 0.0);
    EXPECT_LE((s.p - slot.p).norm(), 0.05) << "t = " << t;
    EXPECT_LE((s.v - slot.v).norm(), 0.05) << "t = " << t;
  }
  expect_within_limits(a, 0.0, 6.0);
}

// Joining far from the slot (14 m) and chasing a slot faster than v_max: the plan end is pulled in
// and J_f saturates, so every replan still passes the check and the limits hold all the way.
TEST(AgentPlanner, ChasesAFarOrTooFastSlotWithinLimits) {
  std::vector<Agent> far{agent({-8, 3, 2}, test::line_slot({0, 0, 1}, {0.5, 0, 0}))};
  test::fly(far, {}, 0.0, 12.0);
  std::vector<Agent> fast{agent({0, 0, 1}, test::line_slot({0, 0, 1}, {3.0, 0, 0}))};
  test::fly(fast, {}, 0.0, 6.0);
  for (const Agent* a : {&far[0], &fast[0]})
    EXPECT_TRUE(std::all_of(a->statuses.begin(), a->statuses.end(), [](PlanStatus s) { return s == PlanStatus::Ok; }));
  EXPECT_LE((far[0].state(at(12.0)).p - far[0].slot(at(12.0), 0.0).p).norm(), 0.05) << "it caught up";
  expect_within_limits(far[0], 0.0, 12.0);
  expect_within_limits(fast[0], 0.0, 6.0);
  EXPECT_GE(fast[0].state(at(6.0)).v.x(), 0.95 * kParams.v_max) << "and chases at full speed";
}

// A wall at x = 3 with a 1.2 m slit; the slot crosses the slit off its centre line, the agent starts
// 1.4 m to the side, so the straight way onto the slot cuts the wall's edge.
TEST(AgentPlanner, FliesThroughAGapKeepingClearance) {
  const DistanceFunction wall = test::boxes({{Eigen::Vector3d(3.0, 3.6, 1.5), Eigen::Vector3d(0.1, 3.0, 2.0)},
                                             {Eigen::Vector3d(3.0, -3.6, 1.5), Eigen::Vector3d(0.1, 3.0, 2.0)}});
  std::vector<Agent> agents{agent({0.5, -1.4, 1}, test::line_slot({0, 0.15, 1}, {1.5, 0, 0}))};
  test::fly(agents, wall, 0.0, 6.0);
  const Agent& a = agents[0];
  const PlannerParams& p = kParams;
  EXPECT_GE(min_obstacle_distance(a, wall, 0.0, 6.0), p.r_a);
  EXPECT_GT(a.state(at(6.0)).p.x(), 6.0) << "it went through";
  EXPECT_LE((a.state(at(6.0)).p - a.slot(at(6.0), 0.0).p).norm(), 0.1) << "and back on its slot";
  expect_within_limits(a, 0.0, 6.0);
}

// Two agents whose slots cross the same point at the same time keep 2 r_a at every common instant.
TEST(AgentPlanner, CrossingAgentsKeepSwarmClearance) {
  std::vector<Agent> agents{agent({-4, 0, 1}, test::line_slot({-4, 0, 1}, {1.5, 0, 0})),
                            agent({0, -4, 1}, test::line_slot({0, -4, 1}, {0, 1.5, 0}))};
  test::fly(agents, {}, 0.0, 6.0);
  const PlannerParams& p = kParams;
  double closest = INFINITY;
  test::for_each_instant(0.0, 6.0, [&](std::int64_t t) {
    closest = std::min(closest, (agents[0].state(t).p - agents[1].state(t).p).norm());
  });
  EXPECT_GE(closest, 2.0 * p.r_a);
  for (const Agent& a : agents) {
    EXPECT_GT((a.state(at(6.0)).p - Eigen::Vector3d(0, 0, 1)).norm(), 4.0) << "both got past the crossing";
    expect_within_limits(a, 0.0, 6.0);
  }
}

// Four agents swap to the antipodes of a 3 m circle through its centre at the same time: all arrive,
// and no pair is ever closer than 2 r_a in the downwash metric (so also in Euclidean distance).
TEST(AgentPlanner, FourAgentsSwapPlacesSafely) {
  const double T = 4.0;
  std::vector<Agent> agents;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d from(3.0 * std::cos(M_PI_2 * i), 3.0 * std::sin(M_PI_2 * i), 1.0),
        to(-from.x(), -from.y(), 1.0);
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(12, 3);  // straight across in T, then hold
    c.row(0) = from.transpose();
    c.row(1) = ((to - from) / T).transpose();
    c.row(6) = to.transpose();
    agents.push_back(agent(from, slot_of(traj::Trajectory(at(0.0), Eigen::Vector2d(T, 100.0), c))));
  }
  test::fly(agents, {}, 0.0, 10.0);
  const PlannerParams& p = kParams;
  double closest = INFINITY;
  test::for_each_instant(0.0, 10.0, [&](std::int64_t t) {
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        closest = std::min(closest, swarm_distance(agents[i].state(t).p - agents[j].state(t).p, p.downwash));
  });
  EXPECT_GE(closest, 2.0 * p.r_a);
  for (const Agent& a : agents) {
    EXPECT_LE((a.state(at(10.0)).p - a.slot(at(10.0), 0.0).p).norm(), 0.05);
    expect_within_limits(a, 0.0, 10.0);
  }
}

// A slot that passes 0.6 m under a hovering agent: 0.6 m > 2 r_a, but in the downwash metric it is
// 0.3 m, so the agent must keep further away vertically (or go round) than it would sideways.
TEST(AgentPlanner, KeepsOutOfAnotherAgentsDownwash) {
  const Eigen::Vector3d hover(2.0, 0.0, 1.6);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
  c.row(0) = hover.transpose();
  std::vector<Agent> agents{agent({0, 0, 1}, test::line_slot({0, 0, 1}, {1.0, 0, 0})),
                            Agent{AgentPlanner(kParams),
                                  State{hover, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
                                  slot_of(traj::Trajectory(at(0.0), Eigen::VectorXd::Constant(1, 100.0), c)),
                                  {},
                                  {},
                                  {}}};
  test::fly(agents, {}, 0.0, 5.0);
  const PlannerParams& p = kParams;
  double closest = INFINITY;
  test::for_each_instant(0.0, 5.0, [&](std::int64_t t) {
    closest = std::min(closest, swarm_distance(agents[0].state(t).p - agents[1].state(t).p, p.downwash));
  });
  EXPECT_GE(closest, 2.0 * p.r_a);
  EXPECT_GT(agents[0].state(at(5.0)).p.x(), 4.0) << "it got past";
  EXPECT_LE((agents[1].state(at(5.0)).p - hover).norm(), 0.05) << "the hovering agent held its slot";
}

// A slot that runs into a wall: the fresh plan must end inside it, so it fails the check (over the
// whole plan here, so that a wall 2 s ahead counts). The previous plan is kept while it is safe and
// long enough, then the agent brakes.
TEST(AgentPlanner, UnsafeSolveKeepsPreviousThenBrakes) {
  const DistanceFunction wall = test::boxes({{Eigen::Vector3d(3.6, 0, 1.5), Eigen::Vector3d(0.4, 5.0, 3.0)}});
  const SlotFunction slot = test::line_slot({0, 0, 1}, {1, 0, 0});
  PlannerParams whole = kParams;
  whole.check_window = 10.0;
  AgentPlanner planner(whole);
  const PlanResult first = planner.replan({at(0.0), State{{0, 0, 1}, {1, 0, 0}, {0, 0, 0}}, slot, {}, wall, {}});
  ASSERT_EQ(first.status, PlanStatus::Ok);
  const traj::Trajectory& previous = first.trajectory;

  auto from_previous = [&](double t) {
    const double s = previous.local_time(at(t));
    return PlanInput{at(t), State{previous.position(s), previous.velocity(s), previous.acceleration(s)}, slot, {}, wall,
                     {}};
  };
  const PlanResult kept = planner.replan(from_previous(0.9));
  EXPECT_EQ(kept.status, PlanStatus::KeptPrevious);
  EXPECT_TRUE(kept.solved);
  EXPECT_LT(kept.candidate.obstacle, kParams.r_a) << "the rejected plan was unsafe";
  EXPECT_EQ(kept.trajectory.t0_ns(), previous.t0_ns());
  EXPECT_EQ(kept.trajectory.coeffs(), previous.coeffs());
  EXPECT_GE(kept.clearance.obstacle, kParams.r_a);

  const double late = previous.duration() - 0.5 * kParams.keep_margin;
  const PlanInput input = from_previous(late);
  const PlanResult brake = planner.replan(input);
  EXPECT_EQ(brake.status, PlanStatus::Braking);
  EXPECT_TRUE(brake.trajectory.position(0.0).isApprox(input.start.p));
  EXPECT_LE(brake.trajectory.velocity(brake.trajectory.duration()).norm(), 1e-12);
  EXPECT_GE(brake.clearance.obstacle, kParams.r_a);

  // A previous plan that an obstacle now blocks is not kept either (the wall leaves no way around).
  PlanInput blocked = from_previous(0.9);
  blocked.distance = test::boxes({{Eigen::Vector3d(3.6, 0, 1.5), Eigen::Vector3d(0.4, 5.0, 3.0)},
                                  {previous.position(2.0), Eigen::Vector3d(0.3, 0.3, 0.3)}});
  AgentPlanner again(whole);
  ASSERT_EQ(again.replan({at(0.0), State{{0, 0, 1}, {1, 0, 0}, {0, 0, 0}}, slot, {}, wall, {}}).status, PlanStatus::Ok);
  EXPECT_EQ(again.replan(blocked).status, PlanStatus::Braking);

  // With no plan to keep, an unsafe first solve brakes at once.
  AgentPlanner fresh(whole);
  const PlanResult at_once = fresh.replan(from_previous(0.9));
  EXPECT_EQ(at_once.status, PlanStatus::Braking);
}

// The DVS stream stops at 2 s: the agent flies its last plan, brakes to a hover short of the wall its
// slot was heading for, and stays there.
TEST(AgentPlanner, LostDvsFliesLastPlanThenBrakesToHover) {
  const DistanceFunction wall = test::boxes({{Eigen::Vector3d(8.5, 0, 1.5), Eigen::Vector3d(0.3, 5.0, 3.0)}});
  std::vector<Agent> agents{agent({0, 0, 1}, test::line_slot({0, 0, 1}, {1.5, 0, 0}))};
  test::fly(agents, wall, 0.0, 2.0);
  agents[0].slot = SlotFunction();
  test::fly(agents, wall, 2.0, 8.0);
  const Agent& a = agents[0];
  const std::vector<PlanStatus> lost(a.statuses.begin() + 10, a.statuses.end());
  ASSERT_EQ(a.statuses[9], PlanStatus::Ok);
  EXPECT_EQ(lost.front(), PlanStatus::KeptPrevious) << "first it flies the last plan";
  const auto braking = std::find(lost.begin(), lost.end(), PlanStatus::Braking);
  ASSERT_NE(braking, lost.end()) << "then it brakes";
  EXPECT_EQ(std::count(lost.begin(), lost.end(), PlanStatus::Braking), 1);
  EXPECT_TRUE(std::all_of(braking + 1, lost.end(), [](PlanStatus s) { return s == PlanStatus::KeptPrevious; }))
      << "and keeps the hover";
  const State end = a.state(at(8.0));
  EXPECT_LE(end.v.norm(), 1e-9);
  EXPECT_LE((end.p - a.state(at(7.0)).p).norm(), 1e-9);
  EXPECT_GE(min_obstacle_distance(a, wall, 0.0, 8.0), kParams.r_a);
  EXPECT_GT(end.p.x(), 4.0) << "it did fly the last plan before braking";
}

TEST(AgentPlanner, RejectsBadInput) {
  PlannerParams bad = kParams;
  bad.v_max = 0.0;
  EXPECT_THROW(AgentPlanner{bad}, std::invalid_argument);
  bad = kParams;
  bad.downwash = 0.5;
  EXPECT_THROW(AgentPlanner{bad}, std::invalid_argument);
  bad = kParams;
  bad.stop_offsets.push_back(NAN);
  EXPECT_THROW(AgentPlanner{bad}, std::invalid_argument);
  AgentPlanner planner(kParams);
  const SlotFunction slot = test::line_slot({0, 0, 1}, {1, 0, 0});
  EXPECT_THROW(planner.replan({at(0.0), State{Eigen::Vector3d::Constant(NAN), {}, {}}, slot, {}, {}, {}}),
               std::invalid_argument);
  const traj::Trajectory planar(0, Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Zero(6, 2));
  EXPECT_THROW(SwarmIndex({planar}, at(0.0)), std::invalid_argument) << "the others' plans are 3-D";
  // A slot that yields NaN is a bad DVS message, not a crash: the agent brakes.
  const SlotFunction broken = [](std::int64_t, double) {
    return Motion{Eigen::Vector3d::Constant(NAN), Eigen::Vector3d::Zero()};
  };
  const PlanResult r = planner.replan({at(0.0), State{{0, 0, 1}, {0, 0, 0}, {0, 0, 0}}, broken, {}, {}, {}});
  EXPECT_EQ(r.status, PlanStatus::Braking);
  EXPECT_FALSE(r.solved);
}

// A pillar dead ahead: the straight guess is a local minimum of the penalties (they push back, not
// aside); the guesses bent sideways find the way around it.
TEST(AgentPlanner, DetoursAroundAnObstacleDeadAhead) {
  const DistanceFunction pillar = test::boxes({{Eigen::Vector3d(2.5, 0, 1.5), Eigen::Vector3d(0.3, 0.3, 3.0)}});
  const SlotFunction slot = test::line_slot({0, 0, 1}, {1.5, 0, 0});
  const PlanInput input{at(0.0), State{{0, 0, 1}, {1.5, 0, 0}, {0, 0, 0}}, slot, {}, pillar, {}};
  PlannerParams straight = kParams;
  straight.detours.clear();
  ASSERT_NE(AgentPlanner(straight).replan(input).status, PlanStatus::Ok) << "the case needs no detour: not a test";
  const PlanResult around = AgentPlanner(kParams).replan(input);
  EXPECT_EQ(around.status, PlanStatus::Ok);
  EXPECT_GE(around.clearance.obstacle, kParams.r_a);
  EXPECT_GT(around.trajectory.position(around.trajectory.duration()).x(), 3.0) << "it passed the pillar";
}

// A drone hovers without a DVS while a neighbour's plan flies straight through it at 2 m/s (a
// neighbour that has not yet heard of it, or cannot brake in time). Braking in place would be hit;
// the fallback steps aside and stops, clear of the neighbour, within the limits.
TEST(AgentPlanner, FallbackStopsClearOfANeighbourFlyingThroughTheBrake) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
  c.row(0) = Eigen::RowVector3d(-2.0, 0.0, 1.0);
  c.row(1) = Eigen::RowVector3d(2.0, 0.0, 0.0);
  const traj::Trajectory through(at(0.0), Eigen::VectorXd::Constant(1, 2.0), c);  // (0, 0, 1) at 1 s
  const SwarmIndex others({through}, at(0.0));
  const PlanInput input{at(0.0), State{{0, 0, 1}, {0, 0, 0}, {0, 0, 0}}, SlotFunction(), &others, {}, {}};
  const PlannerParams& p = kParams;
  ASSERT_LT(
      measure(brake_trajectory(input.start, p.a_max, input.t0_ns), input.t0_ns, {}, {&through}, p.downwash, p.check_dt)
          .agents,
      2.0 * p.r_a)
      << "the brake must be hit: not a test";

  const PlanResult r = AgentPlanner(kParams).replan(input);
  EXPECT_EQ(r.status, PlanStatus::Braking);
  const Clearance flown = measure(r.trajectory, input.t0_ns, {}, {&through}, p.downwash, p.check_dt);
  EXPECT_GE(flown.agents, 2.0 * p.r_a);
  EXPECT_LE(flown.speed, p.limit_tolerance * p.v_max);
  EXPECT_LE(flown.accel, p.limit_tolerance * p.a_max);
  EXPECT_TRUE(r.trajectory.position(0.0).isApprox(input.start.p));
  EXPECT_LE(r.trajectory.velocity(r.trajectory.duration()).norm(), 1e-6) << "it ends at rest";
  EXPECT_EQ(r.clearance.agents, flown.agents) << "the clearance reported is the one flown";

  PlannerParams straight = kParams;
  straight.stop_offsets.clear();
  EXPECT_LT(AgentPlanner(straight).replan(input).clearance.agents, 2.0 * p.r_a) << "without the stops it is hit";
}

// A straight line at 2 m/s along x from x0, starting at t0.
traj::Trajectory cruise(std::int64_t t0, double x0, double duration) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
  c.row(0) = Eigen::RowVector3d(x0, 0.0, 1.0);
  c.row(1) = Eigen::RowVector3d(2.0, 0.0, 0.0);
  return traj::Trajectory(t0, Eigen::VectorXd::Constant(1, duration), c);
}

// A drone that must stop (its DVS is lost) with a neighbour 0.6 m behind at the same 2 m/s, whose
// plan runs through every stopping point ahead. No stop passes; the neighbour brakes at a_max as
// soon as it hears, a replan (0.25 s) late. Braking at a_max it would hit this drone; braking gentler
// gives it the room, and that is the brake flown.
TEST(AgentPlanner, BrakesGentlyWhenANeighbourCloseBehindMustReactFirst) {
  const traj::Trajectory behind = cruise(at(0.0), -0.6, 3.0);
  const SwarmIndex others({behind}, at(0.0));
  const PlanInput input{at(0.0), State{{0, 0, 1}, {2, 0, 0}, {0, 0, 0}}, SlotFunction(), &others, {}, {}};
  PlannerParams p = kParams;
  p.stop_offsets.clear();
  constexpr double kReaction = 0.25;       // s
  const traj::Trajectory reacting = [&] {  // the neighbour's plan up to kReaction, then its brake
    const double s = kReaction;
    const traj::Trajectory brake = brake_trajectory(
        State{behind.position(s), behind.velocity(s), Eigen::Vector3d::Zero()}, p.a_max, at(kReaction));
    Eigen::MatrixXd c(12, 3);
    c << behind.coeffs(), brake.coeffs().topRows<6>();
    Eigen::VectorXd d(2);
    d << kReaction, brake.durations()(0);
    return traj::Trajectory(at(0.0), d, c);
  }();
  const auto gap = [&](const traj::Trajectory& flown) {
    return measure(flown, input.t0_ns, {}, {&reacting}, p.downwash, p.check_dt).agents;
  };
  ASSERT_LT(gap(brake_trajectory(input.start, p.a_max, input.t0_ns)), 2.0 * p.r_a) << "a hard brake is hit: not a test";

  const PlanResult r = AgentPlanner(p).replan(input);
  EXPECT_EQ(r.status, PlanStatus::Braking);
  EXPECT_LT(r.clearance.agents, 2.0 * p.r_a) << "it fails the check, as every stop does";
  EXPECT_GE(gap(r.trajectory), 2.0 * p.r_a) << "but leaves the reacting neighbour room";
  EXPECT_TRUE(r.trajectory.position(0.0).isApprox(input.start.p));
  EXPECT_LE(r.trajectory.velocity(r.trajectory.duration()).norm(), 1e-9) << "it ends at rest";
  EXPECT_LE(r.clearance.accel, p.a_max);

  p.gentle_brakes.clear();
  EXPECT_LT(gap(AgentPlanner(p).replan(input).trajectory), 2.0 * p.r_a) << "without the gentle brakes it is hit";
}

// A slit 0.34 m wide lies 1 m ahead in a wall with no way round, and a neighbour 0.6 m behind flies on
// at the same 2 m/s. Through the slit the drone comes 3 cm short of r_a; every brake is rear-ended.
// The graze is flown (it keeps clear of the neighbour): braking in front of a neighbour a replan late
// is how two drones collided behind a late host. With no one behind, the drone brakes as before.
TEST(AgentPlanner, GrazesAnObstacleRatherThanBrakeInFrontOfANeighbour) {
  constexpr double kHalfSlit = 0.17;  // m
  const DistanceFunction wall =
      test::boxes({{Eigen::Vector3d(2.0, kHalfSlit + 2.5, 1.0), Eigen::Vector3d(1.0, 2.5, 5.0)},
                   {Eigen::Vector3d(2.0, -kHalfSlit - 2.5, 1.0), Eigen::Vector3d(1.0, 2.5, 5.0)}});
  const SlotFunction slot = test::line_slot({0, 0, 1}, {2, 0, 0});
  const traj::Trajectory behind = cruise(at(0.0), -0.6, 4.0);
  PlannerParams p = kParams;
  p.stop_offsets.clear();  // no stop aside that dodges the neighbour: only brakes are left
  const SwarmIndex others({behind}, at(0.0));
  const PlanInput input{at(0.0), State{{0, 0, 1}, {2, 0, 0}, {0, 0, 0}}, slot, &others, wall, {}};
  const PlanResult r = AgentPlanner(p).replan(input);
  EXPECT_EQ(r.status, PlanStatus::Grazing);
  const Clearance flown = measure(r.trajectory, input.t0_ns, wall, {&behind}, p.downwash, p.check_dt, p.check_window);
  EXPECT_GE(flown.agents, 2.0 * p.r_a);
  EXPECT_LT(flown.obstacle, p.r_a) << "it does pass the slit";
  EXPECT_GE(flown.obstacle, kHalfSlit - 0.01);
  EXPECT_LE(flown.speed, p.limit_tolerance * p.v_max);
  EXPECT_LE(flown.accel, p.limit_tolerance * p.a_max);
  EXPECT_GT(r.trajectory.position(r.trajectory.duration()).x(), 3.0) << "and flies on past it";

  PlanInput alone = input;
  alone.others = nullptr;
  const PlanResult brake = AgentPlanner(p).replan(alone);
  EXPECT_EQ(brake.status, PlanStatus::Braking);
  EXPECT_GE(brake.clearance.obstacle, p.r_a);
}

// A tree on the slot's line 2.6 s ahead is past the check window: the plan toward it is flown, and the
// replans to come turn or stop in time. Checked over the whole horizon, the drone would brake now.
TEST(AgentPlanner, AConflictPastTheCheckWindowIsLeftToTheReplansToCome) {
  const DistanceFunction tree = test::boxes({{Eigen::Vector3d(5.4, 0, 1.0), Eigen::Vector3d(0.3, 0.3, 3.0)}});
  const SlotFunction slot = test::line_slot({0, 0, 1}, {2, 0, 0});
  PlannerParams p = kParams;
  p.detours.clear();  // the straight plan only, so that it reaches the tree
  const PlanInput input{at(0.0), State{{0, 0, 1}, {2, 0, 0}, {0, 0, 0}}, slot, {}, tree, {}};
  const PlanResult r = AgentPlanner(p).replan(input);
  ASSERT_LT(measure(r.trajectory, input.t0_ns, tree, {}, p.downwash, p.check_dt).obstacle, p.r_a)
      << "the plan does reach the tree: not a test";
  EXPECT_EQ(r.status, PlanStatus::Ok);
  EXPECT_GE(r.clearance.obstacle, p.r_a);
  p.check_window = p.horizon + 1.0;
  EXPECT_EQ(AgentPlanner(p).replan(input).status, PlanStatus::Braking);
}

}  // namespace
}  // namespace dg::planner
