// DDS samples beyond the limits: msgs::validate refuses them with a reason, so every reader drops and
// counts them before a callback sees them (dds::Reader). And an event that reaches PAAS all the same
// (the runner applies a scenario's own) is refused whole and counted, leaving the swarm as it was.
#include <gtest/gtest.h>

#include "dds/samples.hpp"
#include "formation/paas_host.hpp"
#include "limits/limits.hpp"
#include "msgs/validate.hpp"

namespace dg::test {
namespace {

using Eigen::Vector3d;
using formation::SwarmEvent;

TEST(FaultySamples, AJoinAt1e300IsRefused) {
  auto join = join_event();
  join.positions()[0].x(1e300);
  EXPECT_EQ(msgs::validate(join), "positions[0].x = 1e+300 m is outside ±1100 m");
}

TEST(FaultySamples, AJoinOfId5000IsRefused) {
  auto join = join_event();
  join.agents()[1] = 5000;
  EXPECT_EQ(msgs::validate(join), "agents[1] = 5000 is outside [0, 4095]");
}

TEST(FaultySamples, AGoalAt1e300IsRefused) {
  auto g = goal();
  g.position().y(-1e300);
  EXPECT_EQ(msgs::validate(g), "position.y = -1e+300 m is outside ±1100 m");
  g = goal();
  g.v_max(1e9);
  EXPECT_EQ(msgs::validate(g), "v_max = 1000000000 is above the limit of 50");
}

TEST(FaultySamples, OdometryAndCloudsBeyondTheCoordinateLimitAreRefused) {
  auto odom = odometry();
  odom.position().z(2e3);
  EXPECT_EQ(msgs::validate(odom), "position.z = 2000 m is outside ±1100 m");
  auto scan = cloud();
  scan.points()[7].x(1e30f);
  EXPECT_EQ(msgs::validate(scan), "points[7] is not finite or outside ±1100 m");
}

// The probe of issue 35: a JOIN at 1e300 was taken in, every later assignment then failed on a
// non-finite cost, and with it every later LEAVE.
TEST(FaultyEvents, ARefusedJoinLeavesTheSwarmAsItWasAndLaterLeavesApply) {
  formation::PaasHost host(formation::builtin_shape("square"), {}, {1.25, 5.0, 2.0});
  const SwarmEvent start{1,
                         SwarmEvent::Kind::Join,
                         {0, 1, 2, 3},
                         {Vector3d(0, 0, 1.5), Vector3d(1, 0, 1.5), Vector3d(0, 1, 1.5), Vector3d(1, 1, 1.5)}};
  ASSERT_TRUE(host.on_event(start));
  for (int id : start.agents) host.on_heard(id);
  ASSERT_NE(host.step(0), nullptr);
  EXPECT_FALSE(host.on_event(SwarmEvent{2, SwarmEvent::Kind::Join, {4}, {Vector3d(1e300, 0, 1.5)}}));
  EXPECT_FALSE(host.on_event(SwarmEvent{3, SwarmEvent::Kind::Join, {5000}, {Vector3d(2, 2, 1.5)}}));
  EXPECT_EQ(host.paas()->refused(), 2u);
  EXPECT_EQ(host.paas()->agents(), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(host.step(1), nullptr);  // nothing changed

  ASSERT_TRUE(host.on_event(SwarmEvent{4, SwarmEvent::Kind::Leave, {3}, {}}));
  const formation::Assignment* after = host.step(2);
  ASSERT_NE(after, nullptr);
  EXPECT_EQ(after->slots.size(), 3u);
}

TEST(FaultyEvents, AJoinBeyondTheAgentLimitIsRefusedWhole) {
  formation::Paas paas(formation::builtin_shape("square"));
  std::vector<int> ids;
  std::vector<Vector3d> at;
  for (int i = 0; i < limits::kMaxEventAgents; ++i) ids.push_back(i), at.emplace_back(i, 0, 1.5);
  for (std::uint64_t e = 0; e < limits::kMaxAgents / limits::kMaxEventAgents; ++e) {
    for (int& id : ids) id += e ? limits::kMaxEventAgents : 0;
    ASSERT_TRUE(paas.apply(SwarmEvent{e + 1, SwarmEvent::Kind::Join, ids, at}));
  }
  EXPECT_FALSE(paas.apply(SwarmEvent{99, SwarmEvent::Kind::Join, {4000}, {Vector3d(0, 5, 1.5)}}));
  EXPECT_EQ(paas.agents().size(), static_cast<std::size_t>(limits::kMaxAgents));
  EXPECT_EQ(paas.refused(), 1u);
}

}  // namespace
}  // namespace dg::test
