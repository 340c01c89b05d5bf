#include <gtest/gtest.h>

#include "formation/paas_host.hpp"

#include <set>

namespace {

using dg::formation::PaasHost;
using dg::formation::SwarmEvent;
using Eigen::Vector3d;

constexpr std::int64_t kS = 1'000'000'000;
constexpr dg::formation::Liveness kLiveness{1.25, 5.0, 2.0};

dg::traj::Trajectory hover(const Vector3d& p, std::int64_t t0) {
  Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(dg::traj::kCoeffs, 3);
  coeffs.row(0) = p.transpose();
  return {t0, Eigen::VectorXd::Constant(1, 10.0), coeffs};
}

SwarmEvent join(std::uint64_t id, std::vector<int> agents) {
  SwarmEvent e{id, SwarmEvent::Kind::Join, std::move(agents), {}, ""};
  for (std::size_t i = 0; i < e.agents.size(); ++i) e.positions.emplace_back(2.0 * static_cast<double>(i), 0, 1.5);
  return e;
}

// The start JOIN can reach dg-paas before the shape (dg-paas checks shapes on a thread of its own):
// it waits for the shape instead of being lost, which left a mission without any assignment.
TEST(PaasHost, ANewAssignmentOnlyAfterAChangeAndEventsWaitForAShape) {
  PaasHost host(std::nullopt, {}, kLiveness);
  for (int id : {0, 1, 2}) host.on_heard(id);
  EXPECT_FALSE(host.on_event(join(1, {0, 1, 2})));  // no shape yet: held
  EXPECT_EQ(host.step(0), nullptr);
  EXPECT_TRUE(host.on_shape(dg::formation::builtin_shape("triangle"), 0.0));
  EXPECT_EQ(host.paas()->agents(), (std::vector<int>{0, 1, 2}));
  const dg::formation::Assignment* a = host.step(0);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->slots.size(), 3u);
  EXPECT_EQ(host.step(kS), nullptr);          // nothing changed since
  EXPECT_FALSE(host.on_event(join(1, {3})));  // an event id seen before
  EXPECT_EQ(host.step(kS), nullptr);
}

// The probe's 32-layer shape sent to a swarm of 3: it cannot be formed, so it is refused whole and
// the triangle stays, for this and every later event.
TEST(PaasHost, AShapeOfMoreLayersThanDronesIsRefusedAndTheShapeInForceStays) {
  PaasHost host(dg::formation::builtin_shape("triangle"), {}, kLiveness);
  for (int id : {0, 1, 2, 3}) host.on_heard(id);
  host.on_event(join(1, {0, 1, 2}));
  ASSERT_NE(host.step(0), nullptr);
  std::vector<dg::formation::ShapeLayer> layers;
  for (int z = 0; z < 32; ++z) layers.push_back({double(z), {{{0, 0}, {1, 0}, {0, 1}}, {}}});
  EXPECT_FALSE(host.on_shape(dg::formation::Shape("tower", layers), 0.0));
  EXPECT_EQ(host.paas()->shape().name(), "triangle");
  EXPECT_EQ(host.step(kS), nullptr);
  host.on_event(join(2, {3}));
  const dg::formation::Assignment* a = host.step(kS);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->slots.size(), 4u);
}

// dg-paas's loop: every 20 ms, the plans heard since (each drone in `planning` replans every
// 0.1 s), then the events its evidence calls for.
struct Loop {
  PaasHost& host;
  std::int64_t now = 0;
  std::vector<SwarmEvent> events;

  void run_until(std::int64_t end, const std::set<int>& planning) {
    for (; now < end; now += kS / 50) {
      if (now % (kS / 10) == 0)
        for (int id : planning) host.on_trajectory(id, hover(Vector3d(id, 0, 1.5), now));
      for (SwarmEvent& e : host.liveness(now)) {
        host.on_event({1000 + events.size(), e.kind, e.agents, e.positions, e.reason});
        events.push_back(std::move(e));
      }
    }
  }
};

PaasHost three_drones() {
  PaasHost host(dg::formation::builtin_shape("triangle"), {}, kLiveness);
  host.on_event(join(1, {0, 1, 2}));
  return host;
}

// The slots of the latest assignment, by drone.
std::set<int> slotted(const dg::formation::Assignment* a) {
  std::set<int> out;
  if (a)
    for (const auto& slot : a->slots) out.insert(slot.agent);
  return out;
}

TEST(PaasHost, ADroneWhosePlansStopLeavesOnceAndJoinsAgainWhereItIsWhenItPlansAgain) {
  PaasHost host = three_drones();
  Loop loop{host};
  loop.run_until(kS, {0, 1, 2});
  loop.run_until(3 * kS, {0, 1});  // drone 2's host stalls 2 s
  ASSERT_EQ(loop.events.size(), 1u);
  EXPECT_EQ(loop.events[0].kind, SwarmEvent::Kind::Leave);
  EXPECT_EQ(loop.events[0].agents, std::vector<int>{2});
  EXPECT_EQ(loop.events[0].reason, dg::formation::kReasonPlannerLost);
  EXPECT_EQ(host.paas()->agents(), (std::vector<int>{0, 1}));
  loop.run_until(4 * kS, {0, 1, 2});
  ASSERT_EQ(loop.events.size(), 2u);
  EXPECT_EQ(loop.events[1].kind, SwarmEvent::Kind::Join);
  EXPECT_EQ(loop.events[1].reason, dg::formation::kReasonPlannerBack);
  ASSERT_EQ(loop.events[1].positions.size(), 1u);
  EXPECT_TRUE(loop.events[1].positions[0].isApprox(Vector3d(2, 0, 1.5)));
  EXPECT_EQ(host.paas()->agents(), (std::vector<int>{0, 1, 2}));
}

// dg-paas stopped for 3 s (SIGSTOP, a starved CPU): when it runs again, its loop may judge before
// the listeners have queued what came meanwhile, and then reads the plans in any order.
TEST(PaasHost, AStalledJudgeTakesNoHealthyDroneForGone) {
  PaasHost host = three_drones();
  Loop loop{host};
  loop.run_until(kS, {0, 1, 2});
  loop.now = 4 * kS;
  EXPECT_TRUE(host.liveness(loop.now).empty());
  host.on_trajectory(0, hover(Vector3d(0, 0, 1.5), loop.now));  // drone 0's queued plans first
  host.on_lost(1);  // drone 1's lease ran out meanwhile, on this host's clock
  EXPECT_TRUE(host.liveness(loop.now + kS / 50).empty());
  loop.run_until(6 * kS, {0, 1, 2});
  EXPECT_TRUE(loop.events.empty());
}

// A judge cut off from every drone is no evidence against any of them.
TEST(PaasHost, AJudgeThatHearsNoDroneTakesNoneForGone) {
  PaasHost host = three_drones();
  Loop loop{host};
  loop.run_until(kS, {0, 1, 2});
  loop.run_until(10 * kS, {});
  EXPECT_TRUE(loop.events.empty());
}

// 500 JOINs of drones that never come up: no assignment ever gives them a slot (between processes
// the formation scaled for 504 sent the four real drones out of the mission box), they leave in two
// events after unheard_s, and one that comes up late joins again.
TEST(PaasHost, AJoinerNeverHeardFromGetsNoSlotLeavesAndJoinsAgainIfItComesUp) {
  PaasHost host = three_drones();
  Loop loop{host};
  loop.run_until(kS, {0, 1, 2});
  ASSERT_EQ(slotted(host.step(loop.now)), (std::set<int>{0, 1, 2}));
  std::vector<int> phantoms;
  for (int id = 100; id < 600; ++id) phantoms.push_back(id);
  host.on_event(join(2, {phantoms.begin(), phantoms.begin() + 250}));  // at most 256 drones per event
  host.on_event(join(3, {phantoms.begin() + 250, phantoms.end()}));
  std::set<int> ever_slotted;
  for (std::int64_t end = 2 * kS; end <= 7 * kS; end += kS / 10) {
    loop.run_until(end, {0, 1, 2});
    for (int id : slotted(host.step(loop.now))) ever_slotted.insert(id);
  }
  EXPECT_EQ(ever_slotted, (std::set<int>{0, 1, 2}));
  ASSERT_EQ(loop.events.size(), 2u);
  std::set<int> left;
  for (const SwarmEvent& e : loop.events) {
    EXPECT_EQ(e.kind, SwarmEvent::Kind::Leave);
    EXPECT_EQ(e.reason, dg::formation::kReasonNeverHeard);
    left.insert(e.agents.begin(), e.agents.end());
  }
  EXPECT_EQ(left, std::set<int>(phantoms.begin(), phantoms.end()));
  EXPECT_EQ(host.paas()->agents(), (std::vector<int>{0, 1, 2}));
  loop.run_until(8 * kS, {0, 1, 2, 100});
  EXPECT_EQ(loop.events.back().kind, SwarmEvent::Kind::Join);
  EXPECT_EQ(host.paas()->agents(), (std::vector<int>{0, 1, 2, 100}));
}

// A real joiner is heard within the admission window: one assignment, with it.
TEST(PaasHost, TheAssignmentAfterAJoinWaitsForTheJoinersFirstPlan) {
  PaasHost host = three_drones();
  Loop loop{host};
  loop.run_until(kS, {0, 1, 2});
  ASSERT_EQ(slotted(host.step(loop.now)), (std::set<int>{0, 1, 2}));
  host.on_event(join(2, {3}));
  loop.run_until(kS + kS / 2, {0, 1, 2});
  EXPECT_EQ(host.step(loop.now), nullptr);  // not heard yet, inside admit_s
  loop.run_until(2 * kS, {0, 1, 2, 3});
  EXPECT_EQ(slotted(host.step(loop.now)), (std::set<int>{0, 1, 2, 3}));
}

TEST(PaasHost, AMemberWhoseWriterLostItsLivelinessLeavesOnceAndNoOtherDoes) {
  PaasHost host = three_drones();
  Loop loop{host};
  host.on_trajectory(9, hover(Vector3d(9, 0, 1.5), 0));  // no member
  loop.run_until(kS, {0, 1, 2});
  host.on_lost(1);
  host.on_lost(9);
  loop.run_until(2 * kS, {0, 2});
  ASSERT_EQ(loop.events.size(), 1u);
  EXPECT_EQ(loop.events[0].agents, std::vector<int>{1});
  EXPECT_EQ(loop.events[0].kind, SwarmEvent::Kind::Leave);
}

}  // namespace
