#include <gtest/gtest.h>

#include "planner/agent.hpp"
#include "sim/lidar.hpp"

namespace {

using dg::map::Occupancy;
using dg::planner::Agent;
using dg::planner::AgentParams;
using Eigen::Vector3d;

// A drone 1.5 m over open ground with a pillar 2 m ahead, scanned a few times.
Agent scanned(const AgentParams& params) {
  dg::sim::World w(Eigen::AlignedBox3d(Vector3d(-20, -20, 0), Vector3d(20, 20, 4)));
  w.add(dg::sim::Cylinder{{2.0, 0.0}, 0.3, 0, 4});
  dg::sim::Lidar lidar(dg::sim::LidarParams{});
  Agent agent(0, params);
  const Vector3d pos(0, 0, 1.5);
  for (int i = 0; i < 5; ++i) agent.sense(0, pos, lidar.scan(w, pos, Eigen::Quaterniond::Identity()).points, {}, false);
  return agent;
}

int occupied_near_ground(const Agent& agent) {
  const auto& g = agent.local_map().grid();
  int n = 0;
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Vector3d c = g.center({x, y, z});
        n += c.z() < 0.15 && agent.local_map().occupancy(c) == Occupancy::occupied;
      }
  return n;
}

TEST(Agent, AKnownGroundIsAPlaneUnderItsPlansNotCellsOfItsMap) {
  AgentParams params;
  params.ground_z = 0.0;
  const Agent agent = scanned(params);
  // The pillar is mapped, the ground is not.
  EXPECT_EQ(agent.local_map().occupancy({1.75, 0.0, 1.0}), Occupancy::occupied);
  EXPECT_EQ(occupied_near_ground(agent), 0);
  // Low over the ground the planner reads the height, pushing straight up.
  Vector3d g;
  EXPECT_NEAR(agent.obstacle_distance({-2.0, 1.0, 0.4}, &g), 0.4, 1e-12);
  EXPECT_TRUE(g.isApprox(Vector3d::UnitZ()));
  EXPECT_LT(agent.obstacle_distance({0.0, 0.0, -0.1}), 0.0);
  // Beside the pillar, the map's distance.
  const double beside = agent.obstacle_distance({1.2, 0.0, 1.5}, &g);
  EXPECT_NEAR(beside, 0.5, 0.15);
  EXPECT_LT(g.x(), -0.5);
}

TEST(Agent, WithoutAKnownGroundTheGroundIsMapped) {
  const Agent agent = scanned(AgentParams{});
  EXPECT_GT(occupied_near_ground(agent), 1000);
  EXPECT_NEAR(agent.obstacle_distance({-4.0, 0.0, 0.6}), 0.6, 0.2);
}

}  // namespace
