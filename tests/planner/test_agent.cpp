#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

#include "params/params.hpp"
#include "planner/agent.hpp"
#include "sim/lidar.hpp"
#include "support.hpp"

namespace {

using dg::map::Occupancy;
using dg::planner::Agent;
using dg::planner::AgentParams;
using Eigen::Vector3d;

// A drone 1.5 m over open ground with a pillar 2 m ahead, scanned a few times.
Agent scanned(const AgentParams& params) {
  dg::sim::World w(Eigen::AlignedBox3d(Vector3d(-20, -20, 0), Vector3d(20, 20, 4)));
  w.add(dg::sim::Cylinder{{2.0, 0.0}, 0.3, 0, 4});
  dg::sim::Lidar lidar(dg::params::defaults().lidar);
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
  AgentParams params = dg::planner::test::agent_params();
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

// The mission box's top is a plane above the plans, as the ground is one below them.
TEST(Agent, ACeilingIsAPlaneAboveItsPlans) {
  AgentParams params = dg::planner::test::agent_params();
  params.ground_z = 0.0;
  params.ceiling_z = 3.0;
  const Agent agent = scanned(params);
  Vector3d g;
  EXPECT_NEAR(agent.obstacle_distance({-2.0, 1.0, 2.7}, &g), 0.3, 1e-12);
  EXPECT_TRUE(g.isApprox(-Vector3d::UnitZ()));
  EXPECT_LT(agent.obstacle_distance({-2.0, 1.0, 3.1}), 0.0);
  EXPECT_NEAR(agent.obstacle_distance({-2.0, 1.0, 0.4}), 0.4, 1e-12) << "the ground still below";
  params.ceiling_z.reset();
  EXPECT_GT(scanned(params).obstacle_distance({-2.0, 1.0, 2.7}), 0.3) << "no ceiling without one";
}

TEST(Agent, WithoutAKnownGroundTheGroundIsMapped) {
  const Agent agent = scanned(dg::planner::test::agent_params());
  EXPECT_GT(occupied_near_ground(agent), 1000);
  EXPECT_NEAR(agent.obstacle_distance({-4.0, 0.0, 0.6}), 0.6, 0.2);
}

// A drone rounding a trunk sees its far side only at grazing angles, and that is where it flies next.
// The distance its plans are checked against must not read further than the truth there.
double worst_error_ahead(double R, const Eigen::Vector2d& c, double clearance, double speed,
                         const AgentParams& params) {
  dg::sim::World w(Eigen::AlignedBox3d(Vector3d(-20, -20, 0), Vector3d(20, 20, 4)));
  const double rho = R + clearance, approach = 2.0;  // rho: the path's radius round the trunk
  w.add(dg::sim::Cylinder{c, R, 0, 4});
  // 2 m straight at the trunk's north side, then clockwise round it: north, east, south.
  const auto path = [&](double s) {
    if (s < approach) return Vector3d(c.x() - approach + s, c.y() + rho, 1.5);
    const double th = M_PI / 2 - (s - approach) / rho;
    return Vector3d(c.x() + rho * std::cos(th), c.y() + rho * std::sin(th), 1.5);
  };
  dg::sim::Lidar lidar(dg::params::defaults().lidar);  // with its range noise
  Agent agent(0, params);
  double worst = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 40; ++k) {  // 10 Hz scans
    const double s = 0.1 * speed * k;
    agent.sense(0, path(s), lidar.scan(w, path(s), Eigen::Quaterniond::Identity()).points, {}, false);
    for (int j = 1; j <= 8; ++j) {  // the next 0.4 s of the path
      const Vector3d f = path(s + 0.05 * j * speed);
      worst = std::max(worst, agent.obstacle_distance(f) - w.distance(f));
    }
  }
  return worst;
}

TEST(Agent, ItsObstacleDistanceIsNeverOptimisticWhereItRoundsATrunk) {
  AgentParams params = dg::planner::test::agent_params();
  params.ground_z = 0.0;
  // Trunks of the forests' radii, off the 0.1 m lattice.
  for (const auto& [R, c] :
       {std::pair{0.28, Eigen::Vector2d(0.037, 0.513)}, std::pair{0.15, Eigen::Vector2d(0.071, -0.022)},
        std::pair{0.22, Eigen::Vector2d(-0.05, 0.05)}})
    for (double clearance : {0.2, 0.3, 0.4})
      for (double speed : {1.0, 2.0})
        EXPECT_LE(worst_error_ahead(R, c, clearance, speed, params), 0.0)
            << R << " m trunk, " << clearance << " m from it at " << speed << " m/s";
  // Without the unknown margin the far side of the largest reads 7 cm too far at 0.2 m and 2 m/s.
  params.map.unknown_margin = 0.0;
  EXPECT_GT(worst_error_ahead(0.28, Eigen::Vector2d(0.037, 0.513), 0.2, 2.0, params), 0.03);
}

}  // namespace
