#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "checks.hpp"
#include "formation/paas.hpp"

namespace dg::formation {
namespace {

using Eigen::Vector3d;
using Kind = SwarmEvent::Kind;

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<Vector3d> positions_near(const Vector3d& centre, std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Vector3d> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(centre + Vector3d(u(rng), u(rng), 0.25 * u(rng)));
  return out;
}

std::vector<int> slot_agents(const Assignment& a) {
  std::vector<int> ids;
  for (const Slot& s : a.slots) ids.push_back(s.agent);
  return ids;
}

// Optimal = no cyclic exchange of slots among the agents lowers the total squared motion.
void expect_minimum_motion(const Assignment& a, const std::map<int, Vector3d>& where, const DvsState& dvs) {
  const auto n = static_cast<Eigen::Index>(a.slots.size());
  CostMatrix c(n, n);  // row i: the agent of slot i, so the assignment is the diagonal
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      c(i, j) = (slot_world(a, a.slots[j], dvs) - where.at(a.slots[i].agent)).squaredNorm();
  std::vector<int> diagonal(n);
  for (Eigen::Index i = 0; i < n; ++i) diagonal[i] = static_cast<int>(i);
  EXPECT_TRUE(test::no_improving_cycle(c, diagonal));
}

TEST(Paas, JoinLeaveSequenceOnTheHeartKeepsTheMinimumMotionAssignment) {
  Paas paas(builtin_shape("heart"));
  std::mt19937 rng(9);
  std::map<int, Vector3d> where;  // where every agent is
  const DvsState dvs{Vector3d(0, 0, 1.5), std::nullopt, 1.0};
  std::uint64_t event = 0, seq = 0;
  auto join = [&](int first, int count, const Vector3d& from) {
    SwarmEvent e{++event, Kind::Join, {}, positions_near(from, count, rng)};
    for (int k = 0; k < count; ++k) e.agents.push_back(first + k), where[first + k] = e.positions[k];
    EXPECT_TRUE(paas.apply(e));
  };
  auto leave = [&](const std::vector<int>& ids) {
    for (int id : ids) where.erase(id);
    EXPECT_TRUE(paas.apply(SwarmEvent{++event, Kind::Leave, ids, {}}));
  };
  auto reassign = [&] {
    const Assignment& a = paas.recompute(where, dvs);
    EXPECT_EQ(a.seq, ++seq);
    EXPECT_EQ(a.last_event_id, event);
    std::vector<int> ids;
    for (const auto& entry : where) ids.push_back(entry.first);
    EXPECT_EQ(slot_agents(a), ids);  // every agent exactly one slot, departed agents none
    EXPECT_EQ(paas.agents(), ids);
    expect_minimum_motion(a, where, dvs);
    EXPECT_GE(min_spacing(a), a.l_s * (1 - 1e-12));
    for (const Slot& s : a.slots) where[s.agent] = slot_world(a, s, dvs);  // the swarm flies there
  };
  join(0, 20, Vector3d(0, 0, 1.5));
  reassign();
  join(100, 4, Vector3d(9, 3, 1.5));
  reassign();
  join(200, 6, Vector3d(-8, -6, 1.0));
  reassign();
  leave({3, 101, 203});
  reassign();
  leave({0, 7, 100, 205});
  reassign();
  EXPECT_EQ(paas.agents().size(), 23u);
}

TEST(Paas, EventsAreAppliedExactlyOnceAndBadOnesChangeNothing) {
  Paas paas(builtin_shape("square"));
  const SwarmEvent first{1, Kind::Join, {1, 2, 3}, {Vector3d(0, 0, 1), Vector3d(1, 0, 1), Vector3d(2, 0, 1)}};
  EXPECT_TRUE(paas.apply(first));
  EXPECT_FALSE(paas.apply(first));
  EXPECT_TRUE(paas.apply(SwarmEvent{2, Kind::Leave, {2}, {}}));
  EXPECT_FALSE(paas.apply(SwarmEvent{2, Kind::Join, {7}, {Vector3d::Zero()}}));  // id 2 was used
  EXPECT_EQ(paas.agents(), (std::vector<int>{1, 3}));

  EXPECT_FALSE(paas.apply(SwarmEvent{3, Kind::Join, {1}, {Vector3d::Zero()}}));                      // already present
  EXPECT_TRUE(paas.apply(SwarmEvent{4, Kind::Join, {3, 8}, {Vector3d::Zero(), Vector3d::Ones()}}));  // 8 joins
  EXPECT_FALSE(paas.apply(SwarmEvent{5, Kind::Leave, {42}, {}}));                                    // unknown
  EXPECT_EQ(paas.agents(), (std::vector<int>{1, 3, 8}));

  EXPECT_FALSE(paas.apply(SwarmEvent{6, Kind::Join, {9, 10}, {Vector3d::Zero(), Vector3d(0, kNaN, 0)}}));
  EXPECT_FALSE(paas.apply(SwarmEvent{7, Kind::Join, {9}, {}}));
  EXPECT_FALSE(paas.apply(SwarmEvent{8, Kind::Join, {-1}, {Vector3d::Zero()}}));
  EXPECT_FALSE(paas.apply(SwarmEvent{9, Kind::Leave, {1, 1}, {}}));
  EXPECT_EQ(paas.agents(), (std::vector<int>{1, 3, 8}));
  EXPECT_EQ(paas.recompute().last_event_id, 9u);
}

TEST(Paas, AFailedRecomputeLeavesTheLastAssignment) {
  Paas paas(builtin_shape("frustum"));
  EXPECT_THROW(paas.recompute(), FormationError);  // no agents
  paas.apply(SwarmEvent{1, Kind::Join, {5}, {Vector3d(0, 0, 1)}});
  EXPECT_THROW(paas.recompute(), FormationError);  // 1 agent, 2 layers
  EXPECT_FALSE(paas.assignment());
  paas.apply(SwarmEvent{2, Kind::Join, {6}, {Vector3d(1, 0, 1)}});
  const Assignment first = paas.recompute();
  EXPECT_EQ(first.seq, 1u);

  EXPECT_THROW(paas.recompute({{5, Vector3d(kNaN, 0, 0)}}), FormationError);
  EXPECT_THROW(paas.recompute({}, DvsState{Vector3d::Zero(), std::nullopt, 0.0}), FormationError);
  EXPECT_THROW(paas.recompute({}, DvsState{Vector3d(kNaN, 0, 0), std::nullopt, 1.0}), FormationError);
  EXPECT_EQ(paas.assignment()->seq, 1u);
  EXPECT_NO_THROW(paas.recompute({{999, Vector3d(kNaN, 0, 0)}}));  // not an agent: ignored
  for (std::size_t i = 0; i < first.slots.size(); ++i)             // the NaN was never stored
    EXPECT_EQ(paas.assignment()->slots[i].offset, first.slots[i].offset);

  paas.apply(SwarmEvent{3, Kind::Leave, {5, 6}, {}});
  EXPECT_THROW(paas.recompute(), FormationError);
  EXPECT_EQ(paas.assignment()->seq, 2u);
}

TEST(Paas, ShapeChangeTakesEffectAtTheNextRecompute) {
  Paas paas(builtin_shape("heart"));
  std::mt19937 rng(2);
  SwarmEvent join{1, Kind::Join, {}, positions_near(Vector3d::Zero(), 12, rng)};
  for (int i = 0; i < 12; ++i) join.agents.push_back(i);
  paas.apply(join);
  EXPECT_EQ(paas.recompute().layers.size(), 1u);
  paas.set_shape(builtin_shape("frustum"), 0.0);
  const Assignment& a = paas.recompute();
  EXPECT_EQ(a.seq, 2u);
  ASSERT_EQ(a.layers.size(), 2u);
  EXPECT_EQ(a.layers[0].count, 8);
}

TEST(Paas, SameInputsSameBits) {
  auto run = [] {
    Paas paas(builtin_shape("pentagram"));
    std::mt19937 rng(4);
    SwarmEvent join{1, Kind::Join, {}, positions_near(Vector3d(1, 2, 3), 40, rng)};
    for (int i = 0; i < 40; ++i) join.agents.push_back(3 * i);
    paas.apply(join);
    paas.apply(SwarmEvent{2, Kind::Leave, {3, 9}, {}});
    return paas.recompute({{0, Vector3d(5, 5, 5)}}, DvsState{Vector3d(1, 1, 1), 2.0, 1.3});
  };
  const Assignment a = run(), b = run();
  ASSERT_EQ(a.slots.size(), b.slots.size());
  EXPECT_EQ(std::memcmp(&a.r, &b.r, sizeof a.r), 0);
  for (std::size_t i = 0; i < a.slots.size(); ++i) {
    EXPECT_EQ(a.slots[i].agent, b.slots[i].agent);
    EXPECT_EQ(std::memcmp(a.slots[i].offset.data(), b.slots[i].offset.data(), 3 * sizeof(double)), 0);
  }
}

// The gap benchmark flies the diamond 3.5 m wide (the paper's), far wider than its safe spacing;
// a width too narrow for the count never packs the drones closer than l_s.
TEST(Paas, DesiredWidthSetsTheScaleButNeverBelowTheSafeOne) {
  const Shape diamond = builtin_shape("diamond4");
  const Formation safe = make_formation(diamond, 4);
  FormationParams wide;
  wide.width = 3.5;
  const Formation f = make_formation(diamond, 4, wide);
  EXPECT_NEAR(f.r / f.r0 * y_extent(f), 3.5, 1e-9);
  EXPECT_GT(f.r, 1.5 * safe.r);
  FormationParams narrow;
  narrow.width = 0.1;
  EXPECT_EQ(make_formation(diamond, 4, narrow).r, safe.r);
  FormationParams bad;
  bad.width = -1.0;
  EXPECT_THROW(make_formation(diamond, 4, bad), FormationError);

  Paas paas(diamond);
  paas.apply(
      {1, Kind::Join, {0, 1, 2, 3}, {Vector3d(0, 0, 1), Vector3d(1, 0, 1), Vector3d(0, 1, 1), Vector3d(1, 1, 1)}});
  EXPECT_EQ(paas.recompute().r, safe.r);
  paas.set_shape(diamond, 3.5);
  EXPECT_EQ(paas.recompute().r, f.r);
  EXPECT_THROW(paas.set_shape(diamond, std::nan("")), FormationError);
}

TEST(Paas, AssignHandlesMoreSlotsOrMoreAgents) {
  const Formation f = make_formation(builtin_shape("hexagon"), 7);
  std::mt19937 rng(6);
  const auto where = positions_near(Vector3d::Zero(), 9, rng);
  const Assignment fewer = assign(f, {4, 2, 9}, {where[0], where[1], where[2]});
  EXPECT_EQ(slot_agents(fewer), (std::vector<int>{2, 4, 9, -1, -1, -1, -1}));
  std::vector<int> many(9);
  for (int i = 0; i < 9; ++i) many[i] = 10 + i;
  const Assignment more = assign(f, many, where);
  int assigned = 0;
  for (const Slot& s : more.slots) assigned += s.agent >= 0;
  EXPECT_EQ(assigned, 7);
  EXPECT_THROW(assign(f, {1, 1}, {where[0], where[1]}), FormationError);
  EXPECT_THROW(assign(f, {1, 2}, {where[0]}), FormationError);
}

}  // namespace
}  // namespace dg::formation
