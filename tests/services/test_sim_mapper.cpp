// dg-sim and dg-mapper as separate processes over DDS: a joined drone gets odometry and LiDAR
// scans of the scenario's world, and forwarded clouds become an OctoMap in which the wall is
// occupied and the opening is free.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <thread>

#include "OccupancyMap.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "map/cloud_filter.hpp"
#include "map/occupancy_map.hpp"
#include "msgs/convert.hpp"
#include "params/params.hpp"
#include "sim/lidar.hpp"
#include "sim/world.hpp"
#include "support/child.hpp"
#include "support/eventually.hpp"
#include "util/yaml.hpp"

using namespace dg;
using namespace std::chrono_literals;

namespace {
const std::string kWorld = std::string(DG_TEST_DATA) + "/gap_world.yaml";
}  // namespace
using test::eventually;

TEST(SimService, JoinedDroneGetsOdometryAndScansOfTheWorld) {
  test::private_domain(20);
  // The plan exactly: the odometry and the scan origin are where the drone joined.
  test::Child sim("dg-sim", {kWorld, "--log-level", "warn", "--disturbance", "ideal"});
  ASSERT_TRUE(sim.started());
  dds::Participant node(dds::NodeOptions("test-sim", msg::SENDER_TEST));
  std::mutex mutex;
  std::optional<msg::Odometry> odom;
  std::optional<map::Cloud> scan;
  auto odom_in = node.reader(dds::topic::Odometry,
                             [&](const msg::Odometry& m) {
                               std::lock_guard<std::mutex> lock(mutex);
                               odom = m;
                             },
                             {4});
  auto scan_in = node.reader(dds::topic::Scan,
                             [&](const msg::PointCloud& m) {
                               std::lock_guard<std::mutex> lock(mutex);
                               scan = msgs::from_msg(m);
                             },
                             {4});
  auto events = node.writer(dds::topic::SwarmEvent);
  ASSERT_TRUE(events->wait_for_readers(1, 20s));
  msg::SwarmEvent join;
  msgs::to_msg(formation::SwarmEvent{1, formation::SwarmEvent::Kind::Join, {4}, {{-3, 0, 1.5}}}, join);
  ASSERT_TRUE(events->write(join));

  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return odom && scan;
  }));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(odom->agent(), 4);
  EXPECT_NEAR(odom->position().x(), -3, 1e-9);  // hovering where it joined
  EXPECT_NEAR(odom->position().z(), 1.5, 1e-9);
  EXPECT_NEAR(scan->origin.x(), -3, 1e-9);
  ASSERT_GT(scan->points.size(), 500u);
  // 3 m ahead is the wall: many returns on its face (x = -0.2) beside the opening, and a return
  // behind it only along a ray that passed through the opening or around the world's edge.
  int on_wall = 0;
  for (const auto& p : scan->points) {
    if (std::abs(p.x() + 0.2f) < 0.1f && std::abs(p.y()) > 1.0f) ++on_wall;
    if (p.x() <= 0.25f) continue;
    const Eigen::Vector3d o = scan->origin, d = p.cast<double>() - o;
    for (double x : {-0.2, 0.2}) {
      const double y = std::abs(o.y() + d.y() * (x - o.x()) / d.x());
      if (y < 5.0) {  // the wall spans the world's y extent
        EXPECT_LT(y, 1.05) << "through the wall";
      }
    }
  }
  EXPECT_GT(on_wall, 50);
}

TEST(MapperService, ForwardedCloudsBecomeAMapWithTheWallOccupiedAndTheGapFree) {
  test::private_domain(40);
  test::Child mapper("dg-mapper", {"--bounds", "-10,-5,0,10,5,4", "--log-level", "warn"});
  ASSERT_TRUE(mapper.started());
  dds::Participant node(dds::NodeOptions("test-mapper", msg::SENDER_TEST));
  std::mutex mutex;
  std::optional<msg::OccupancyMap> latest;
  auto maps = node.reader(dds::topic::OccupancyMap, [&](const msg::OccupancyMap& m) {
    std::lock_guard<std::mutex> lock(mutex);
    latest = m;
  });
  auto clouds = node.writer(dds::topic::SwarmCloud);
  ASSERT_TRUE(clouds->wait_for_readers(1, 20s));

  // A drone flying toward the gap, forwarding its FoV cloud at 10 Hz like an outline agent.
  const auto world = sim::World::from_yaml(util::Yaml::load_file(kWorld)["world"]);
  sim::Lidar lidar(dg::params::defaults().lidar);
  std::uint64_t sent = 0;
  ASSERT_TRUE(eventually(
      [&] {
        const Eigen::Vector3d p(-6.0 + 0.1 * static_cast<double>(sent % 40), 0.0, 1.5);
        const auto s = lidar.scan(world, p, Eigen::Quaterniond::Identity());
        msg::PointCloud m;
        msgs::to_msg(1,
                     map::Cloud{s.origin, map::select_fov_cloud(s.points, s.origin, Eigen::Vector3d::UnitX(),
                                                                dg::params::defaults().agent.fov)},
                     m);
        clouds->write(m);
        ++sent;
        std::lock_guard<std::mutex> lock(mutex);
        return latest && latest->insertions() >= 30;
      },
      30s));

  std::lock_guard<std::mutex> lock(mutex);
  const auto decoded = map::OccupancyMap::decode(
      latest->octree(), Eigen::AlignedBox3d(msgs::from_vec3(latest->min()), msgs::from_vec3(latest->max())),
      latest->resolution());
  EXPECT_TRUE(decoded.occupied({-0.1, 1.6, 1.5}));  // wall beside the opening
  EXPECT_TRUE(decoded.occupied({-0.1, -1.6, 1.5}));
  EXPECT_FALSE(decoded.occupied({0.0, 0.0, 1.5}));   // the opening
  EXPECT_FALSE(decoded.occupied({-3.0, 0.0, 1.5}));  // space the drone flew through
}
