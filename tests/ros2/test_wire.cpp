// dg-ros2 as a separate process, read by Cyclone DDS (cyclone-echo) as a ROS 2 node would read it: by
// ROS 2's topic and type names, with ROS 2's default QoS, in no partition. A mirror under another
// name, type name, reliability or partition reaches no reader, and its checks below fail.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "OccupancyMap.h"
#include "Odometry.h"
#include "dds/node.hpp"
#include "map/mapper.hpp"
#include "map/occupancy_map.hpp"
#include "msgs/convert.hpp"
#include "support/child.hpp"
#include "support/echo_lines.hpp"

using namespace dg;
using namespace std::chrono_literals;
using test::Fields;
using test::num;
using test::of;
using test::read_echo;

namespace {

msg::Odometry odometry(int drone) {
  msg::Odometry m;
  m.agent(drone);
  m.position(msgs::to_vec3({1.5 + drone, -2.0, 1.25}));
  m.velocity(msgs::to_vec3({0.5, 0.0, 0.25}));
  m.yaw(0.3 * (drone + 1));
  return m;
}

}  // namespace

TEST(Ros2Wire, CycloneReadsEveryMirrorByRos2NamesTypesAndQos) {
  test::private_domain(90);
  setenv("CYCLONEDDS_URI", "file://" DG_CYCLONE_CONFIG, 1);
  const std::string log = testing::TempDir() + "cyclone-echo-" + std::to_string(getpid()) + ".log";
  dds::Participant node(dds::NodeOptions("test-ros2", msg::SENDER_TEST));
  auto odom0 = node.writer(dds::topic::Odometry, 0);
  auto odom1 = node.writer(dds::topic::Odometry, 1);
  auto plans = node.writer(dds::topic::AgentTrajectory, 0);
  auto maps = node.writer(dds::topic::OccupancyMap);
  auto dvs = node.writer(dds::topic::Dvs);
  auto assignments = node.writer(dds::topic::FormationAssignment);

  // More poses than fastddsgen estimates a sequence at (100), so the writers must size each sample,
  // and over 64 KiB a path, so it travels to Cyclone in fragments.
  test::Child ros2("dg-ros2", {"--log-level", "warn", "--path-poses", "1000"});
  ASSERT_TRUE(ros2.started());
  ASSERT_TRUE(odom1->wait_for_readers(1, 20s)) << "dg-ros2 does not hear the odometry";
  test::Child echo("cyclone-echo", {std::getenv("DG_DOMAIN"), "40", "0", "1"}, log);
  ASSERT_TRUE(echo.started());

  // A wall of the map, a plan of drone 0 (x = t for 2 s) and a DVS standing at (4, 0, 1.5) with both.
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(-4, -4, 0), Eigen::Vector3d(4, 4, 3));
  map::Mapper mapper(map::MapperParams{bounds, 0.2});
  map::Points wall;
  for (float y = -3.0f; y < 3.0f; y += 0.1f)
    for (float z = 0.5f; z < 2.5f; z += 0.1f) wall.emplace_back(2.0f, y, z);
  mapper.insert(Eigen::Vector3d(-3, 0, 1.5), wall);
  msg::OccupancyMap map_msg;
  map_msg.min(msgs::to_vec3(bounds.min()));
  map_msg.max(msgs::to_vec3(bounds.max()));
  map_msg.resolution(0.2);
  map_msg.octree(mapper.serialize());
  const auto voxels = map::OccupancyMap::decode(map_msg.octree(), bounds, 0.2).occupied_centres().size();
  ASSERT_GT(voxels, 200u);  // beyond the estimate too (12 bytes each)

  Eigen::MatrixXd plan_coeffs = Eigen::MatrixXd::Zero(6, 3);
  plan_coeffs(1, 0) = 1.0;
  msg::AgentTrajectory plan;
  Eigen::MatrixXd dvs_coeffs = Eigen::MatrixXd::Zero(6, 5);
  dvs_coeffs.row(0) << 4.0, 0.0, 1.5, 1.0, 1.0;
  msg::DvsTrajectory dvs_msg;
  msgs::to_msg(traj::Trajectory(node.clock().now_ns(), Eigen::VectorXd::Constant(1, 60.0), dvs_coeffs), 1, dvs_msg);
  formation::Assignment a;
  a.seq = 1;
  a.r = 1.0;
  a.l_min = 1.0;
  a.l_s = 0.6;
  for (int id : {0, 1}) {
    formation::Slot s;
    s.agent = id;
    s.offset = Eigen::Vector3d(0.0, id ? 0.5 : -0.5, 0.0);
    s.shape_xy = s.offset.head<2>();
    a.slots.push_back(s);
  }
  msg::FormationAssignment assignment;
  msgs::to_msg(a, assignment);
  ASSERT_TRUE(dvs->write(dvs_msg));
  ASSERT_TRUE(assignments->write(assignment));

  // Odometry at 50 Hz (dg-ros2 passes at most 20 Hz on), a plan and a map every 0.5 s, until Cyclone
  // has heard every mirror.
  const auto heard_all = [&] {
    const auto lines = read_echo(log);
    return !of(lines, "odom", "drone", "0").empty() && !of(lines, "odom", "drone", "1").empty() &&
           lines.count("path") && lines.count("map") && lines.count("formation");
  };
  const auto start = std::chrono::steady_clock::now();
  bool done = false;
  for (int k = 0; !done && std::chrono::steady_clock::now() < start + 30s; ++k) {
    auto o0 = odometry(0), o1 = odometry(1);
    odom0->write(o0);
    odom1->write(o1);
    if (k % 25 == 0) {
      msgs::to_msg(traj::Trajectory(node.clock().now_ns(), Eigen::VectorXd::Constant(1, 2.0), plan_coeffs), 0, plan);
      plans->write(plan);
      maps->write(map_msg);
      done = heard_all();
    }
    std::this_thread::sleep_for(20ms);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // A second more at 50 Hz, to count what passes the rate limit.
  const auto counted_from = read_echo(log);
  for (int k = 0; k < 50; ++k) {
    auto o0 = odometry(0), o1 = odometry(1);
    odom0->write(o0);
    odom1->write(o1);
    std::this_thread::sleep_for(20ms);
  }
  echo.signal(SIGTERM);
  echo.wait(5s);
  EXPECT_TRUE(ros2.stop()) << "dg-ros2 did not exit cleanly";
  const auto lines = read_echo(log);
  ASSERT_TRUE(done) << "Cyclone did not hear every mirror in " << seconds << " s; it printed:\n"
                    << std::ifstream(log).rdbuf();

  // Every mirror's writer, as Cyclone discovered it.
  const std::map<std::string, std::string> types = {{"rt/dg/drone_0/odom", "nav_msgs::msg::dds_::Odometry_"},
                                                    {"rt/dg/drone_1/odom", "nav_msgs::msg::dds_::Odometry_"},
                                                    {"rt/dg/drone_0/path", "nav_msgs::msg::dds_::Path_"},
                                                    {"rt/dg/map", "sensor_msgs::msg::dds_::PointCloud2_"},
                                                    {"rt/dg/formation", "visualization_msgs::msg::dds_::MarkerArray_"}};
  for (const auto& [topic, type] : types) {
    const auto writers = of(lines, "writer", "topic", topic);
    ASSERT_FALSE(writers.empty()) << topic;
    for (const auto& w : writers) {
      EXPECT_EQ(w.at("type"), type);
      EXPECT_EQ(w.at("reliable"), "1") << topic;
      EXPECT_EQ(w.at("volatile"), "1") << topic;
      EXPECT_EQ(w.at("partitions"), "0") << topic;
    }
  }

  const double now_s = 1e-9 * static_cast<double>(node.clock().now_ns());
  for (int drone : {0, 1}) {
    const auto odoms = of(lines, "odom", "drone", std::to_string(drone));
    const auto before = of(counted_from, "odom", "drone", std::to_string(drone)).size();
    std::cout << "Cyclone received " << odoms.size() << " nav_msgs/Odometry of drone " << drone << " ("
              << odoms.size() - before << " in the last second of 50 Hz)\n";
    EXPECT_LE(odoms.size() - before, 25u) << "more than 20 Hz mirrored";
    const Fields& f = odoms.back();
    const msg::Odometry sent = odometry(drone);
    EXPECT_EQ(f.at("frame"), "world");
    EXPECT_EQ(f.at("child"), "drone_" + std::to_string(drone));
    EXPECT_NEAR(num(f, "sec") + 1e-9 * num(f, "nanosec"), now_s, 60.0);  // stamped on the mission clock
    EXPECT_NEAR(num(f, "x"), sent.position().x(), 1e-6);
    EXPECT_NEAR(num(f, "y"), sent.position().y(), 1e-6);
    EXPECT_NEAR(num(f, "z"), sent.position().z(), 1e-6);
    EXPECT_NEAR(num(f, "qz"), std::sin(0.5 * sent.yaw()), 1e-6);
    EXPECT_NEAR(num(f, "qw"), std::cos(0.5 * sent.yaw()), 1e-6);
    EXPECT_NEAR(num(f, "vx"), 0.5 * std::cos(sent.yaw()), 1e-6);  // in the drone's frame
    EXPECT_NEAR(num(f, "vy"), -0.5 * std::sin(sent.yaw()), 1e-6);
    EXPECT_NEAR(num(f, "vz"), 0.25, 1e-6);
  }

  const Fields path = of(lines, "path", "drone", "0").back();
  EXPECT_EQ(path.at("frame"), "world");
  EXPECT_EQ(path.at("poses"), "1000");
  EXPECT_NEAR(num(path, "first_x"), 0.0, 1e-6);
  EXPECT_NEAR(num(path, "last_x"), 2.0, 1e-6);

  const Fields cloud = lines.find("map")->second;
  EXPECT_EQ(cloud.at("frame"), "world");
  EXPECT_EQ(cloud.at("height"), "1");
  EXPECT_EQ(cloud.at("width"), std::to_string(voxels));
  EXPECT_EQ(cloud.at("point_step"), "12");
  EXPECT_EQ(cloud.at("row_step"), std::to_string(12 * voxels));
  EXPECT_EQ(cloud.at("bytes"), std::to_string(12 * voxels));
  EXPECT_EQ(cloud.at("dense"), "1");
  EXPECT_EQ(cloud.at("fields"), "x:0:7:1,y:4:7:1,z:8:7:1");

  const Fields formation = lines.find("formation")->second;
  EXPECT_EQ(formation.at("slots"), "2");
  EXPECT_EQ(formation.at("markers"), "5");  // DELETEALL, the DVS centre and extent, two slots
  std::remove(log.c_str());
}
