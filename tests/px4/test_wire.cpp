// dg-px4 and the emulated PX4 of dg-sim --px4 as separate processes, one drone: Cyclone DDS
// (cyclone-px4-echo) reads both sides' PX4 topics with types its own idlc makes from the same IDL,
// by PX4's names and type names and with PX4's reader QoS; a vehicle taken out of offboard (as a
// ground station would, by a VehicleCommand) leaves the swarm within a second.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>

#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "formation/paas.hpp"
#include "msgs/convert.hpp"
#include "px4/link.hpp"
#include "px4/setpoint.hpp"
#include "support/child.hpp"
#include "support/echo_lines.hpp"
#include "support/eventually.hpp"

using namespace dg;
using namespace std::chrono_literals;
using test::Fields;
using test::num;
using test::of;

namespace {

const std::string kScenario = std::string(DG_SCENARIOS) + "/triangle3-join.yaml";
const Eigen::Vector3d kJoinAt(1.0, 2.0, 1.5);  // ENU: NED (2, 1, -1.5)

// Drone 0 joins the swarm where it hovers (the emulated PX4 is made there, disarmed, in hold).
void join(dds::Writer<msg::SwarmEvent>& events) {
  formation::SwarmEvent e;
  e.kind = formation::SwarmEvent::Kind::Join;
  e.agents = {0};
  e.positions = {kJoinAt};
  e.reason = "test";
  msg::SwarmEvent m;
  msgs::to_msg(e, m);
  m.event_id(util::unique_event_id(0));
  events.write(m);
}

std::vector<std::string> sim_args() {
  return {kScenario, "--id", "0", "--px4", "--disturbance", "ideal", "--log-level", "warn"};
}

}  // namespace

TEST(Px4Wire, CycloneReadsTheBridgesAndTheEmulatedPx4sTopicsByPx4sNamesTypesAndQos) {
  test::private_domain(170);
  setenv("CYCLONEDDS_URI", "file://" DG_CYCLONE_CONFIG, 1);
  const std::string log = testing::TempDir() + "cyclone-px4-echo-" + std::to_string(getpid()) + ".log";
  dds::Participant node(dds::NodeOptions("test-px4", msg::SENDER_TEST));
  auto events = node.writer(dds::topic::SwarmEvent);
  test::Child echo("cyclone-px4-echo", {std::getenv("DG_DOMAIN"), "25", "px4_0"}, log);
  ASSERT_TRUE(echo.started());
  test::Child sim("dg-sim", sim_args());
  test::Child bridge("dg-px4", {"--id", "0", "--log-level", "warn"});
  ASSERT_TRUE(sim.started() && bridge.started());
  join(*events);
  // Engaged: Cyclone hears PX4 say armed and in offboard.
  const bool engaged =
      test::eventually([&] { return !of(test::read_echo(log), "status", "nav_state", "14").empty(); }, 20s);
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(bridge.stop()) << "dg-px4 did not exit cleanly";
  EXPECT_TRUE(sim.stop()) << "dg-sim did not exit cleanly";
  echo.signal(SIGTERM);
  echo.wait(5s);
  const auto lines = test::read_echo(log);
  ASSERT_TRUE(engaged) << "Cyclone never heard the emulated PX4 in offboard; it printed:\n"
                       << std::ifstream(log).rdbuf();

  // Every writer as Cyclone discovered it: PX4's types, best effort; PX4's own writers (here the
  // emulated one's) transient local, as its client makes them.
  const std::map<std::string, std::pair<std::string, std::string>> writers = {
      {"rt/px4_0/fmu/in/trajectory_setpoint", {"px4_msgs::msg::dds_::TrajectorySetpoint_", "0"}},
      {"rt/px4_0/fmu/in/offboard_control_mode", {"px4_msgs::msg::dds_::OffboardControlMode_", "0"}},
      {"rt/px4_0/fmu/in/vehicle_command", {"px4_msgs::msg::dds_::VehicleCommand_", "0"}},
      {"rt/px4_0/fmu/out/vehicle_odometry", {"px4_msgs::msg::dds_::VehicleOdometry_", "1"}},
      {"rt/px4_0/fmu/out/vehicle_status_v1", {"px4_msgs::msg::dds_::VehicleStatus_", "1"}}};
  for (const auto& [topic, expected] : writers) {
    const auto found = of(lines, "writer", "topic", topic);
    ASSERT_FALSE(found.empty()) << topic;
    for (const auto& w : found) {
      EXPECT_EQ(w.at("type"), expected.first) << topic;
      EXPECT_EQ(w.at("reliable"), "0") << topic;
      EXPECT_EQ(w.at("transient_local"), expected.second) << topic;
    }
  }

  // The bridge held where the drone was, in NED, until the (absent) agent's plan: velocity 0, the
  // acceleration PX4's own (NaN), jerk and yaw rate not given, the heading it found (ENU east, NED
  // pi/2).
  const auto setpoints = lines.equal_range("setpoint");
  ASSERT_NE(setpoints.first, setpoints.second);
  const Fields& s = std::prev(setpoints.second)->second;
  EXPECT_NEAR(num(s, "x"), 2.0, 1e-3);
  EXPECT_NEAR(num(s, "y"), 1.0, 1e-3);
  EXPECT_NEAR(num(s, "z"), -1.5, 1e-3);
  EXPECT_EQ(num(s, "vx"), 0.0);
  EXPECT_TRUE(std::isnan(num(s, "ax")));
  EXPECT_TRUE(std::isnan(num(s, "jx")));
  EXPECT_TRUE(std::isnan(num(s, "yawspeed")));
  EXPECT_NEAR(num(s, "yaw"), M_PI / 2, 1e-3);
  EXPECT_GT(num(s, "t"), 0.0) << "stamped on PX4's boot clock";

  const Fields& h = lines.find("heartbeat")->second;
  EXPECT_EQ(h.at("position"), "1");
  EXPECT_EQ(h.at("velocity"), "1");
  EXPECT_EQ(h.at("acceleration"), "1");
  EXPECT_EQ(h.at("attitude"), "0");
  EXPECT_EQ(h.at("body_rate"), "0");

  // Offboard (176: custom main mode 6), then arming (400), for MAV_SYS_ID 1, from outside.
  const auto offboard = of(lines, "command", "command", "176");
  ASSERT_FALSE(offboard.empty());
  EXPECT_EQ(num(offboard.front(), "param1"), 1.0);
  EXPECT_EQ(num(offboard.front(), "param2"), 6.0);
  EXPECT_EQ(offboard.front().at("target_system"), "1");
  EXPECT_EQ(offboard.front().at("external"), "1");
  const auto arm = of(lines, "command", "command", "400");
  ASSERT_FALSE(arm.empty());
  EXPECT_EQ(num(arm.front(), "param1"), 1.0);

  const Fields& o = lines.find("odometry")->second;
  EXPECT_EQ(o.at("frame"), "1");  // NED
  EXPECT_EQ(o.at("velocity_frame"), "1");
  EXPECT_NEAR(num(o, "x"), 2.0, 1e-3);
  EXPECT_NEAR(num(o, "y"), 1.0, 1e-3);
  EXPECT_NEAR(num(o, "z"), -1.5, 1e-3);
  const auto statuses = of(lines, "status", "nav_state", "14");
  EXPECT_EQ(statuses.back().at("arming_state"), "2");
  EXPECT_EQ(statuses.back().at("system_id"), "1");
  std::remove(log.c_str());
}

// A ground station takes the vehicle into hold: PX4 leaves offboard, and the drone leaves the swarm,
// with the reason, within a second; the bridge then stops its heartbeat.
TEST(Px4Wire, AVehicleTakenOutOfOffboardLeavesTheSwarmWithinASecond) {
  test::private_domain(171);
  dds::Participant node(dds::NodeOptions("test-px4", msg::SENDER_TEST));
  auto events = node.writer(dds::topic::SwarmEvent);
  std::mutex mutex;
  std::optional<std::int64_t> left_ns;
  std::string reason;
  auto heard = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    const formation::SwarmEvent e = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(mutex);
    if (e.kind == formation::SwarmEvent::Kind::Leave && !left_ns) {
      left_ns = node.clock().now_ns();
      reason = e.reason;
    }
  });
  std::atomic<int> status_nav{-1};
  std::atomic<std::int64_t> last_heartbeat_ns{0};
  px4_link::Handlers h;  // a ground station's view: PX4's status, and the bridge's heartbeat
  h.status = [&](const px4_msgs::msg::VehicleStatus& m) { status_nav = m.nav_state(); };
  px4_link::Link station(node, "px4_0", px4_link::Side::Companion, std::move(h));
  px4_link::Handlers hb;
  hb.heartbeat = [&](const px4_msgs::msg::OffboardControlMode&) { last_heartbeat_ns = node.clock().now_ns(); };
  dds::Participant listening(dds::NodeOptions("test-px4-listener", msg::SENDER_TEST));  // a topic each per participant
  px4_link::Link listener(listening, "px4_0", px4_link::Side::Autopilot, std::move(hb));
  test::Child sim("dg-sim", sim_args());
  test::Child bridge("dg-px4", {"--id", "0", "--log-level", "warn"});
  ASSERT_TRUE(sim.started() && bridge.started());
  join(*events);
  ASSERT_TRUE(test::eventually([&] { return status_nav == 14; }, 20s)) << "never in offboard";
  const std::int64_t switched = node.clock().now_ns();
  station.write(px4::command(px4::Command::Hold, 1, 0));
  ASSERT_TRUE(test::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return left_ns.has_value();
      },
      5s));
  const double seconds = 1e-9 * static_cast<double>(*left_ns - switched);
  std::printf("offboard left by a ground station's hold: LEAVE heard %.3f s later (%s)\n", seconds, reason.c_str());
  EXPECT_LT(seconds, 1.0);
  EXPECT_NE(reason.find("left offboard for hold"), std::string::npos) << reason;
  std::this_thread::sleep_for(300ms);
  EXPECT_LT(last_heartbeat_ns.load(), *left_ns) << "the bridge went on commanding after the drone left";
  EXPECT_EQ(status_nav, 4) << "PX4 stays in hold";
  EXPECT_TRUE(bridge.stop());
  EXPECT_TRUE(sim.stop());
}
