// The guidance cycle in closed loop: plan at 5 Hz, fly the first 0.2 s of each plan, replan from the
// state reached, and check what the agents would fly (design.md §7 quantities) at every sampled time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "formation/paas.hpp"
#include "guidance/guidance.hpp"
#include "map/mapper.hpp"
#include "map/occupancy_map.hpp"
#include "params/params.hpp"
#include "sim/lidar.hpp"
#include "sim/world.hpp"

namespace dg::guidance {
namespace {

constexpr std::int64_t kCycleNs = 200'000'000;  // 5 Hz
constexpr double kCycle = 0.2, kVmax = 2.0, kAmax = 7.0, kInf = std::numeric_limits<double>::infinity();

formation::Assignment paas(const std::string& shape, int n) {
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < n; ++i) {
    ids.push_back(i);
    at.emplace_back(-7.0, 0.3 * i, 1.5);
  }
  return formation::solve_paas(formation::builtin_shape(shape), ids, at);
}

// The gap benchmark's formation: the diamond of 4, 3.5 m wide.
formation::Assignment wide_diamond() {
  formation::Assignment a = paas("diamond4", 4);
  a.r = formation::scale_for_width(a, 3.5);
  return a;
}

sim::World gap_world(double width, double center_y) {
  sim::World world(Eigen::AlignedBox3d(Eigen::Vector3d(-20, -10, 0), Eigen::Vector3d(20, 10, 4)));
  world.add(sim::GapWall{0.0, width, 0.4, center_y});
  return world;
}

struct Flight {
  int cycles = 0, holds = 0;
  int flickers = 0;                                   // the target of two cycles ago chosen again after a different one
  PlanCheck flown{kInf, kInf, 0.0, 0.0, kInf, kInf};  // over everything flown
  double min_alpha = kInf, max_alpha = 0.0, max_offset = 0.0;  // offset: centroid from the start-goal line
  DvsHead state;                                               // where the flight ended
};

// Closed loop from `start` at rest until the centroid rests within 5 cm of the goal. Plans see
// `env`; what is flown is checked against `truth` (default: env itself).
Flight fly(Guidance& guidance, const formation::Assignment& a, const Vector5d& start, const Eigen::Vector3d& goal,
           const Environment* env, int max_cycles, const Environment* truth = nullptr) {
  if (!truth) truth = env;
  Flight f;
  GuidanceInput in;
  in.assignment = &a;
  in.goal = goal;
  in.v_max = kVmax;
  in.a_max = kAmax;
  in.env = env;
  in.state = DvsHead::Zero();
  in.state.col(0) = start;
  const Eigen::Vector3d line = (goal - start.head<3>()).normalized();
  // What a plan aims at: the primitive's direction and shape, or the goal (any variant reaching it
  // ends there undeformed).
  struct Target {
    bool set = false;
    int yaw = 0, pitch = 0;
    double r = 0.0, alpha = 1.0;
    bool operator==(const Target& o) const {
      return set && o.set && yaw == o.yaw && pitch == o.pitch && r == o.r && alpha == o.alpha;
    }
  };
  Target last, before_last;
  auto target = [&](const DvsPlan& plan) {
    if (!plan.primitive) return Target{};
    const Primitive& p = *plan.primitive;
    return p.to_goal ? Target{true, 0, 0, a.r, 1.0} : Target{true, p.yaw, p.pitch, p.r, p.alpha};
  };
  for (; f.cycles < max_cycles; ++f.cycles) {
    in.start_ns = f.cycles * kCycleNs;
    const DvsPlan plan = guidance.plan(in);
    f.holds += plan.status != PlanStatus::Ok;
    const Target now = target(plan);
    f.flickers += now == before_last && !(now == last);
    before_last = last;
    last = now;
    const PlanCheck c = check_plan(plan.trajectory, a, truth, 0.01, kCycle);
    f.flown = f.flown.worst(c);
    for (int k = 0; k <= 20; ++k) {
      const Eigen::VectorXd s = plan.trajectory.position(kCycle * k / 20);
      f.min_alpha = std::min(f.min_alpha, s(kAlpha));
      f.max_alpha = std::max(f.max_alpha, s(kAlpha));
      const Eigen::Vector3d d = s.head<3>() - start.head<3>();
      f.max_offset = std::max(f.max_offset, (d - d.dot(line) * line).norm());
    }
    in.state = state_at(plan.trajectory, in.start_ns + kCycleNs);
    if ((in.state.col(0).head<3>() - goal).norm() < 0.05 && in.state.col(1).norm() < 0.05) break;
  }
  f.state = in.state;
  return f;
}

// Gap benchmark of issue 6: diamond4 3.5 m wide, 7 m before a gap wall, goal 7 m past it.
void expect_through_gap(double width, double center_y) {
  const sim::World world = gap_world(width, center_y);
  const WorldEnvironment env(world);
  const formation::Assignment a = wide_diamond();
  Guidance guidance(dg::params::defaults().guidance);
  const Eigen::Vector3d goal(7.0, center_y, 1.5);
  const Flight f = fly(guidance, a, Dvs{{-7.0, 0.0, 1.5}, a.r, 1.0}.to_vector(), goal, &env, 120);
  // A finished plan may dip into the margin by graze_slack (guidance.hpp says why), no further.
  const double clearance = guidance.params().r_agent + guidance.params().margin - guidance.params().graze_slack;
  EXPECT_EQ(f.holds, 0);
  EXPECT_EQ(f.flickers, 0);
  EXPECT_LT((f.state.col(0).head<3>() - goal).norm(), 0.05) << "did not reach the goal in " << f.cycles << " cycles";
  EXPECT_GE(f.flown.min_clearance, clearance);
  EXPECT_GE(f.flown.min_spacing, a.l_s);
  EXPECT_LE(f.flown.max_speed, 1.02 * kVmax);
  EXPECT_LE(f.flown.max_acc, 1.02 * kAmax);
  EXPECT_NEAR(f.state(kAlpha, 0), 1.0, 0.01);  // undeformed again at the goal
  EXPECT_NEAR(f.state(kR, 0), a.r, 0.01 * a.r);
}

// As dg-guidance runs it: on the swarm map decoded from an OctoMap of LiDAR scans taken on the
// approach, not on the ground truth. The map's 0.2 m cells blur the wall by up to a cell, so the
// check against the real wall is that no slot comes within r_a of it.
TEST(GuidanceGap, ThroughTheDecodedSwarmMap) {
  const sim::World world = gap_world(2.4, 0.0);
  map::Mapper mapper(map::MapperParams{world.bounds()});
  sim::Lidar lidar(dg::params::defaults().lidar);
  for (int k = 0; k < 40; ++k) {
    const auto scan =
        lidar.scan(world, Eigen::Vector3d(-7.0 + 0.15 * k, 0.3 * std::sin(k), 1.5), Eigen::Quaterniond::Identity());
    ASSERT_EQ(mapper.insert(scan.origin, scan.points), map::CloudStatus::accepted);
  }
  const auto decoded = map::OccupancyMap::decode(mapper.serialize(), world.bounds(), mapper.params().resolution);
  const MapEnvironment mapped(decoded);
  const WorldEnvironment truth(world);
  const formation::Assignment a = wide_diamond();
  Guidance guidance(dg::params::defaults().guidance);
  const Eigen::Vector3d goal(7.0, 0.0, 1.5);
  const Flight f = fly(guidance, a, Dvs{{-7.0, 0.0, 1.5}, a.r, 1.0}.to_vector(), goal, &mapped, 120, &truth);
  EXPECT_EQ(f.holds, 0);
  EXPECT_LT((f.state.col(0).head<3>() - goal).norm(), 0.05) << "did not reach the goal in " << f.cycles << " cycles";
  EXPECT_GE(f.flown.min_clearance, guidance.params().r_agent);
  EXPECT_GE(f.flown.min_spacing, a.l_s);
}

// Agents that know the ground forward no ground returns: the guidance still keeps the DVS off the
// floor of the mission box, as a plane, whether or not the map holds obstacles.
TEST(MapEnvironment, TheMissionBoxFloorIsAGroundPlane) {
  const sim::World world = gap_world(2.4, 0.0);
  map::Mapper mapper(map::MapperParams{world.bounds()});
  ASSERT_EQ(mapper.insert({-7.0, 0.0, 1.5}, {Eigen::Vector3f(-3.0f, 0.0f, 3.5f)}), map::CloudStatus::accepted);
  const auto decoded = map::OccupancyMap::decode(mapper.serialize(), world.bounds(), mapper.params().resolution);
  const MapEnvironment env(decoded);
  Eigen::Vector3d g;
  EXPECT_NEAR(env.distance({-5.0, 2.0, 0.3}, &g), 0.3, 1e-12);
  EXPECT_TRUE(g.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(env.occupied({-5.0, 2.0, -0.05}));
  EXPECT_FALSE(env.occupied({-5.0, 2.0, 0.5}));
  // Near the mapped point, the map's distance.
  EXPECT_LT(env.distance({-3.0, 0.0, 3.0}), 0.6);
  // A map with nothing occupied reads its clamp, and the environment the height.
  const auto none = map::OccupancyMap::decode(map::Mapper(map::MapperParams{world.bounds()}).serialize(),
                                              world.bounds(), mapper.params().resolution);
  EXPECT_EQ(none.distance({-6.0, 0.0, 1.5}), none.field().max_distance());
  EXPECT_NEAR(MapEnvironment(none).distance({-6.0, 0.0, 1.5}), 1.5, 1e-12);
}

TEST(GuidanceGap, Width3_2) { expect_through_gap(3.2, 0.0); }
TEST(GuidanceGap, Width2_8) { expect_through_gap(2.8, 0.0); }
TEST(GuidanceGap, Width2_4) { expect_through_gap(2.4, 0.0); }
TEST(GuidanceGap, Width2_0) { expect_through_gap(2.0, 0.0); }
TEST(GuidanceGap, Width1_6) { expect_through_gap(1.6, 0.0); }
// A DVS already deeper in the margin than graze_slack allows (squeezed in the gap itself) is measured
// against where its slots are: it is not held there for good, and it flies out without coming closer.
// It starts at rest, so the launch gain's plan comes first, grazes and holds; the hold ends the launch.
TEST(GuidanceGap, ADvsStartingInsideTheSlackFliesOutWithoutComingCloser) {
  const sim::World world = gap_world(1.6, 0.0);
  const WorldEnvironment env(world);
  const formation::Assignment a = wide_diamond();
  Guidance guidance(dg::params::defaults().guidance);
  const double limit = guidance.params().r_agent + guidance.params().margin - guidance.params().graze_slack;
  auto clearance = [&](double r) {
    const Eigen::Matrix3Xd slots = slot_positions(a, Dvs{{0.0, 0.0, 1.5}, r, 2.5});
    double d = kInf;
    for (Eigen::Index i = 0; i < slots.cols(); ++i) d = std::min(d, env.distance(slots.col(i)));
    return d;
  };
  double lo = 0.1 * a.r, hi = a.r;  // the scale at which the slots start 2 cm inside the slack
  for (int it = 0; it < 50; ++it) ((clearance(0.5 * (lo + hi)) > limit - 0.02) ? lo : hi) = 0.5 * (lo + hi);
  const double start = clearance(lo);
  ASSERT_NEAR(start, limit - 0.02, 1e-3);
  const Eigen::Vector3d goal(7.0, 0.0, 1.5);
  const Flight f = fly(guidance, a, Dvs{{0.0, 0.0, 1.5}, lo, 2.5}.to_vector(), goal, &env, 120);
  EXPECT_LT((f.state.col(0).head<3>() - goal).norm(), 0.05) << "did not reach the goal in " << f.cycles << " cycles";
  EXPECT_GE(f.flown.min_clearance, start - 0.005);  // flown sampled at 10 ms, checked at check_dt
}
// 3 m before a 2.4 m gap, the paper's score shrank the 3.5 m diamond to a quarter of its scale
// (r 0.89 m; the slots moved 1.33 m on average). A stretch fits too and moves the slots less.
TEST(GuidanceSearch, PicksTheVariantThatMovesTheSlotsLeast) {
  const sim::World world = gap_world(2.4, 0.0);
  const WorldEnvironment env(world);
  const formation::Assignment a = wide_diamond();
  PrimitiveSearch search(dg::params::defaults().guidance.search);
  const std::optional<Primitive> p = search.search({-3.0, 0.0, 1.5}, {7.0, 0.0, 1.5}, a, a.l_s, 0.3, &env);
  ASSERT_TRUE(p);
  auto mean_move = [&](double r, double alpha) {
    double sum = 0.0;
    for (const formation::Slot& slot : a.slots)
      sum += Eigen::Vector2d((alpha * r - a.r) * slot.offset.x(), (r / alpha - a.r) * slot.offset.y()).norm() / a.r0;
    return sum / static_cast<double>(a.slots.size());
  };
  EXPECT_GT(p->r, 0.4 * a.r) << "alpha " << p->alpha;
  EXPECT_LT(mean_move(p->r, p->alpha), 1.0) << "r " << p->r << ", alpha " << p->alpha;
}
// A halted hexagon with three of its seven slots among thin trees just behind them, more than the
// second tier's share (0.34). Every slot can step aside, and ahead is free: the search must find the
// way out, not hold the formation there for good (forest-random deadlocked so; docs/decisions.md D1).
TEST(GuidanceSearch, AFormationWithMoreSlotsAmongTreesThanTheSecondTierAllowsStillGetsOut) {
  const formation::Assignment a = paas("hexagon", 7);
  const Eigen::Vector3d p_W(0.0, 0.0, 1.5);
  const Eigen::Matrix3Xd slots = slot_positions(a, Dvs{p_W, a.r, 1.0});
  sim::World world(Eigen::AlignedBox3d(Eigen::Vector3d(-20, -10, 0), Eigen::Vector3d(20, 10, 4)));
  // The three slots farthest apart (every other corner), each with a pole 0.1 m behind it.
  std::vector<Eigen::Index> corners;
  for (Eigen::Index i = 0; i < slots.cols(); ++i)
    if ((slots.col(i) - p_W).head<2>().norm() > 0.5 * a.r) corners.push_back(i);
  ASSERT_EQ(corners.size(), 6u);
  std::sort(corners.begin(), corners.end(), [&](Eigen::Index i, Eigen::Index j) {
    return std::atan2(slots(1, i), slots(0, i)) < std::atan2(slots(1, j), slots(0, j));
  });
  for (std::size_t k = 0; k < corners.size(); k += 2)
    world.add(sim::Cylinder{slots.col(corners[k]).head<2>() - Eigen::Vector2d(0.1, 0.0), 0.05, 0, 4});
  const WorldEnvironment env(world);
  PrimitiveSearch search(dg::params::defaults().guidance.search);
  const double clearance = 0.3;
  int blocked = 0;
  for (Eigen::Index i = 0; i < slots.cols(); ++i) blocked += env.distance(slots.col(i)) < clearance;
  ASSERT_EQ(blocked, 3);
  ASSERT_GT(blocked, search.params().max_sidestep_fraction * 7);
  const std::optional<Primitive> p = search.search(p_W, {7.0, 0.0, 1.5}, a, a.l_s, clearance, &env);
  ASSERT_TRUE(p);
  EXPECT_TRUE(p->sidestep);
  EXPECT_GT(p->direction.x(), 0.5);
}
// The frustum of 12 has 8 slots below and 4 above, so its layers sit 1/3 m below and 2/3 m above
// p_W, the slots' centroid (decisions.md D44). The body c_o scores spans the layers about their
// middle: a thin slab midway between them, 0.48 m from every slot, is inside it. A body about p_W
// sampled past the slab, under the bottom layer, where the formation is not.
TEST(GuidanceSearch, TheBodySpansTheLayersAboutTheirMiddle) {
  const formation::Assignment a = paas("frustum", 12);
  const Eigen::Vector3d p_W(-3.0, 0.0, 2.0), goal(7.0, 0.0, 2.0);
  const double middle = p_W.z() + 1.0 / 6.0;
  for (const formation::Slot& slot : a.slots) ASSERT_NEAR(std::abs(p_W.z() + slot.offset.z() - middle), 0.5, 1e-9);
  const sim::World open(Eigen::AlignedBox3d(Eigen::Vector3d(-20, -10, 0), Eigen::Vector3d(20, 10, 5)));
  sim::World slab = open;
  slab.add(sim::Box{Eigen::Vector3d(-20, -10, middle - 0.02), Eigen::Vector3d(20, 10, middle + 0.02)});
  const WorldEnvironment open_env(open), slab_env(slab);
  PrimitiveSearch search(dg::params::defaults().guidance.search);
  const std::optional<Primitive> free = search.search(p_W, goal, a, a.l_s, 0.3, &open_env);
  search.reset();
  const std::optional<Primitive> inside = search.search(p_W, goal, a, a.l_s, 0.3, &slab_env);
  ASSERT_TRUE(free && inside);
  EXPECT_FALSE(inside->sidestep) << "every slot keeps its clearance";
  EXPECT_GT(inside->cost, free->cost + 0.1) << "the slab is scored as inside the body";
}
TEST(GuidanceGap, OffsetLeft) { expect_through_gap(2.4, 1.5); }
// A quarter metre off the line the DVS flies a 2 deg primitive with a mild stretch through the gap.
// The hysteresis kept that stretch over the undeformed primitive to the goal, and the DVS came to
// rest stretched there, never formed (the gap benchmark's t_f).
TEST(GuidanceGap, SlightlyOffTheLineItEndsUndeformedAtTheGoal) { expect_through_gap(2.8, -0.25); }
TEST(GuidanceGap, OffsetRight) { expect_through_gap(2.0, -1.0); }

TEST(GuidanceFreeSpace, FliesStraightUndeformed) {
  const formation::Assignment a = paas("hexagon", 7);
  Guidance guidance(dg::params::defaults().guidance);
  const Eigen::Vector3d goal(6.0, 3.0, 2.0);
  const Flight f = fly(guidance, a, Dvs{{-4.0, 0.0, 1.5}, a.r, 1.0}.to_vector(), goal, nullptr, 80);
  EXPECT_EQ(f.holds, 0);
  EXPECT_LT((f.state.col(0).head<3>() - goal).norm(), 0.05);
  EXPECT_LT(f.max_offset, 0.05);
  // The optimizer keeps spacing_slack (2 %) above l_s, which a percent of stretch can trade for.
  EXPECT_GT(f.min_alpha, 0.98);
  EXPECT_LT(f.max_alpha, 1.02);
  EXPECT_LE(f.flown.max_speed, 1.02 * kVmax);
  EXPECT_GE(f.flown.min_spacing, a.l_s * (1.0 - 1e-3));
}

// Free space, the DVS at sigma flying at v along x, the goal 40 m ahead.
GuidanceInput flying_along_x(const formation::Assignment& a, const Vector5d& sigma, double v) {
  GuidanceInput in;
  in.assignment = &a;
  in.goal = sigma.head<3>() + Eigen::Vector3d(40.0, 0.0, 0.0);
  in.state = DvsHead::Zero();
  in.state.col(0) = sigma;
  in.state.col(1).x() = v;
  return in;
}

// A formation left stretched (alpha 1.3, as after a joiner came in from the side) in free space is
// back in its shape within 2 s, not only at the goal 40 m ahead: the pull to the undeformed shape
// acts all along the plan. Without it, alpha returned along the whole receding horizon.
TEST(GuidanceFreeSpace, AStretchedFormationIsBackInShapeWithinTwoSeconds) {
  const formation::Assignment a = paas("diamond4", 4);
  auto alpha_after_2s = [&](double w_shape) {
    GuidanceParams params = dg::params::defaults().guidance;
    params.optimizer.w_shape = w_shape;
    Guidance guidance(params);
    GuidanceInput in = flying_along_x(a, Dvs{{0.0, 0.0, 1.5}, a.r, 1.3}.to_vector(), kVmax);
    for (int k = 0; k < 10; ++k) {
      in.start_ns = k * kCycleNs;
      const DvsPlan plan = guidance.plan(in);
      EXPECT_EQ(plan.status, PlanStatus::Ok) << plan.reason;
      in.state = state_at(plan.trajectory, in.start_ns + kCycleNs);
    }
    return in.state(kAlpha, 0);
  };
  EXPECT_GT(alpha_after_2s(0.0), 1.1) << "without the pull it stays stretched: else not a test";
  EXPECT_NEAR(alpha_after_2s(dg::params::defaults().guidance.optimizer.w_shape), 1.0, 0.03);
}

// From rest the first launch is quick (the launch gain); a later start from rest, as after a wait,
// is not: it gets the plain time weight, as a DVS with no launch gain at all.
TEST(GuidanceLaunch, TheFirstLaunchFromRestIsQuickALaterOneIsNot) {
  const formation::Assignment a = paas("diamond4", 4);
  auto speed_at = [&](Guidance& guidance, double v0, double t) {
    const DvsPlan plan = guidance.plan(flying_along_x(a, Dvs{{0.0, 0.0, 1.5}, a.r, 1.0}.to_vector(), v0));
    EXPECT_EQ(plan.status, PlanStatus::Ok) << plan.reason;
    return plan.trajectory.velocity(t).head<3>().norm();
  };
  GuidanceParams plain_params = dg::params::defaults().guidance;
  plain_params.launch_gain = 1.0;
  Guidance gained(dg::params::defaults().guidance), plain(plain_params), relaunched(dg::params::defaults().guidance);
  speed_at(relaunched, 1.5, 0.0);  // in flight: launched
  const double first = speed_at(gained, 0.0, 0.4), without = speed_at(plain, 0.0, 0.4),
               later = speed_at(relaunched, 0.0, 0.4);
  EXPECT_GT(first, 1.5 * without) << "0.4 s after the first launch";
  EXPECT_NEAR(later, without, 0.05 * without) << "a later start from rest has no launch gain";
}

// After a join or a leave the scale moves from the old r to the new one without a jump: continuous
// with the state flown, at a rate the contour-point speed limit allows, without a large overshoot.
void expect_scale_follows(int before, int after) {
  const formation::Assignment old_a = paas("hexagon", before), new_a = paas("hexagon", after);
  ASSERT_GT(std::abs(old_a.r - new_a.r), 0.05) << "the test needs counts with different scales";
  Guidance guidance(dg::params::defaults().guidance);
  GuidanceInput in;
  in.assignment = &new_a;
  in.goal = Eigen::Vector3d(20.0, 0.0, 1.5);
  in.state = DvsHead::Zero();
  in.state.col(0) = Dvs{{0.0, 0.0, 1.5}, old_a.r, 1.0}.to_vector();
  in.state.col(1).x() = 1.5;  // in flight
  const DvsPlan plan = guidance.plan(in);
  ASSERT_EQ(plan.status, PlanStatus::Ok) << plan.reason;
  EXPECT_EQ(plan.assignment_seq, new_a.seq);
  const traj::Trajectory& t = plan.trajectory;
  EXPECT_NEAR(t.position(0.0)(kR), old_a.r, 1e-9);  // continuous with the state flown
  EXPECT_NEAR(t.velocity(0.0)(kR), 0.0, 1e-9);
  const double lo = std::min(old_a.r, new_a.r), hi = std::max(old_a.r, new_a.r);
  double r_min = lo, r_max = hi, rate = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const double s = t.duration() * k / 200;
    r_min = std::min(r_min, t.position(s)(kR));
    r_max = std::max(r_max, t.position(s)(kR));
    rate = std::max(rate, std::abs(t.velocity(s)(kR)));
  }
  EXPECT_GT(r_min, lo - 0.25 * (hi - lo));
  EXPECT_LT(r_max, hi + 0.25 * (hi - lo));
  EXPECT_LT(rate, kVmax);
  // Within two seconds of flight the scale has settled on the new r (no obstacle asks otherwise).
  const Flight f =
      fly(guidance, new_a, Dvs{{0.0, 0.0, 1.5}, old_a.r, 1.0}.to_vector(), Eigen::Vector3d(6, 0, 1.5), nullptr, 10);
  EXPECT_NEAR(f.state(kR, 0), new_a.r, 0.02 * new_a.r);
}

TEST(GuidanceScale, FollowsJoin) { expect_scale_follows(7, 12); }

// Formation feedback: with every member on its slot the DVS flies at v_max; with one 5 m behind, it
// waits (the speed limit falls to wait_floor, 10 %) instead of running away from it.
TEST(GuidanceFeedback, WaitsForALaggingMember) {
  const formation::Assignment a = paas("hexagon", 7);
  auto top_speed = [&](double lag) {
    GuidanceInput in;
    in.assignment = &a;
    in.goal = Eigen::Vector3d(40.0, 0.0, 1.5);
    in.state = DvsHead::Zero();
    in.state.col(0) = Dvs{{0.0, 0.0, 1.5}, a.r, 1.0}.to_vector();
    const Eigen::Matrix3Xd slots = slot_positions(a, Dvs::from_vector(in.state.col(0)));
    std::map<int, Eigen::Vector3d> positions;
    for (std::size_t i = 0; i < a.slots.size(); ++i) positions[a.slots[i].agent] = slots.col(Eigen::Index(i));
    positions[a.slots[0].agent].x() -= lag;
    in.positions = &positions;
    Guidance guidance(dg::params::defaults().guidance);
    const DvsPlan plan = guidance.plan(in);
    EXPECT_EQ(plan.status, PlanStatus::Ok) << plan.reason;
    double v = 0.0;
    for (int k = 0; k <= 200; ++k)
      v = std::max(v, plan.trajectory.velocity(plan.trajectory.duration() * k / 200).head<3>().norm());
    return v;
  };
  const GuidanceParams p = dg::params::defaults().guidance;
  EXPECT_GT(top_speed(0.0), 0.9 * kVmax);
  EXPECT_GT(top_speed(p.wait_lag), 0.9 * kVmax) << "a small lag is no reason to slow down";
  // The limit is a sampled penalty, soft at a tenth of v_max: the DVS creeps at most 15 %.
  EXPECT_LT(top_speed(5.0), 0.15 * kVmax);
}
TEST(GuidanceScale, FollowsLeave) { expect_scale_follows(7, 4); }

// While the formation waits (speed limit at wait_floor) the first guess's pieces last many seconds;
// from a DVS still changing its scale (as right after a join, where this was seen in frustum12) a
// quintic that long swung r through zero, the cost was undefined at the start and the swarm braked.
TEST(GuidanceFeedback, WaitingFromAStateThatStillRescalesPlans) {
  const formation::Assignment a = paas("hexagon", 7);
  GuidanceInput in;
  in.assignment = &a;
  in.goal = Eigen::Vector3d(20.0, 0.0, 1.5);
  in.state = DvsHead::Zero();
  in.state.col(0) = Dvs{{0.0, 0.0, 1.5}, a.r, 1.0}.to_vector();
  in.state.col(1) = Dvs{{0.5, 0.0, 0.0}, -0.1, 0.0}.to_vector();
  in.state.col(2) = Dvs{{0.0, 0.0, 0.0}, 1.6, 0.0}.to_vector();
  const Eigen::Matrix3Xd slots = slot_positions(a, Dvs::from_vector(in.state.col(0)));
  std::map<int, Eigen::Vector3d> positions;
  for (std::size_t i = 0; i < a.slots.size(); ++i) positions[a.slots[i].agent] = slots.col(Eigen::Index(i));
  positions[a.slots[0].agent].x() -= 5.0;
  in.positions = &positions;
  Guidance guidance(dg::params::defaults().guidance);
  const DvsPlan plan = guidance.plan(in);
  ASSERT_EQ(plan.status, PlanStatus::Ok) << plan.reason;
  EXPECT_NE(plan.diagnostics.lbfgs, traj::LbfgsStatus::NaN);
  EXPECT_GT(plan.diagnostics.check->min_r, 0.5 * a.r);
}

// Bad input: a Hold plan with a reason, braking to rest where the DVS is, never a throw.
void expect_hold(Guidance& guidance, const GuidanceInput& in, const std::string& why) {
  DvsPlan plan;
  ASSERT_NO_THROW(plan = guidance.plan(in));
  EXPECT_EQ(plan.status, PlanStatus::Hold);
  EXPECT_NE(plan.reason.find(why), std::string::npos) << plan.reason;
  ASSERT_FALSE(plan.trajectory.empty());
  const traj::Trajectory& t = plan.trajectory;
  EXPECT_LT((state_at(t, in.start_ns) - in.state).norm(), 1e-9);
  EXPECT_LT(t.velocity(t.duration()).norm(), 1e-9);
  EXPECT_LT((t.position(t.duration()).head<3>() - in.state.col(0).head<3>()).norm(), 1.0);
}

// A hold brakes the centroid but stops r and alpha where they are: a scale shrinking fast at the
// moment of the hold must not be carried through zero (which left the DVS unusable for good).
TEST(GuidanceHold, StopsTheScaleWhereItIs) {
  DvsHead state = DvsHead::Zero();
  state.col(0) = Dvs{{0.0, 0.0, 1.5}, 0.5, 1.2}.to_vector();
  state.col(1) << 1.5, 0.0, 0.0, -2.0, -0.5;
  const traj::Trajectory hold = hold_trajectory(state, kAmax, 0);
  for (int k = 0; k <= 400; ++k) {
    const Vector5d s = hold.position(hold.duration() * k / 400);
    EXPECT_GT(s(kR), 0.0);
    EXPECT_GT(s(kAlpha), 0.0);
  }
  EXPECT_NEAR(hold.position(hold.duration())(kR), 0.5, 1e-9);
  EXPECT_NEAR(hold.position(hold.duration())(kAlpha), 1.2, 1e-9);
  EXPECT_LT(hold.velocity(hold.duration()).norm(), 1e-9);
}

TEST(GuidanceBadInput, HoldsPosition) {
  const sim::World world = gap_world(2.0, 0.0);
  const WorldEnvironment env(world);
  formation::Assignment a = paas("diamond4", 4);
  Guidance guidance(dg::params::defaults().guidance);
  GuidanceInput in;
  in.start_ns = 123;
  in.state = DvsHead::Zero();
  in.state.col(0) = Dvs{{-5.0, 0.0, 1.5}, a.r, 1.0}.to_vector();
  in.state.col(1).x() = 1.0;
  in.goal = Eigen::Vector3d(5.0, 0.0, 1.5);
  in.env = &env;
  expect_hold(guidance, in, "no assignment");

  formation::Assignment empty = a;
  empty.slots.clear();
  in.assignment = &empty;
  expect_hold(guidance, in, "empty");

  in.assignment = &a;
  in.goal = Eigen::Vector3d(0.0, 3.0, 1.5);  // inside the wall
  expect_hold(guidance, in, "goal");

  in.goal = Eigen::Vector3d(5.0, 0.0, 1.5);
  in.v_max = -1.0;
  expect_hold(guidance, in, "v_max");

  in.v_max = kVmax;
  in.state(0, 0) = std::nan("");
  DvsPlan plan;
  ASSERT_NO_THROW(plan = guidance.plan(in));
  EXPECT_EQ(plan.status, PlanStatus::Hold);
  EXPECT_TRUE(plan.trajectory.empty());  // no position to hold: nothing to send
}

}  // namespace
}  // namespace dg::guidance
