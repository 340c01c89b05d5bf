// Sampling a plan into PX4's setpoints (NaN rules, yaw), PX4's offboard rules in the emulated PX4
// (refused without the heartbeat, accepted after, a failsafe when it stops) and dg-px4's bridge
// flying that PX4 in lockstep, with no DDS (docs/px4.md).
#include <gtest/gtest.h>

#include <cmath>

#include "params/params.hpp"
#include "px4/autopilot.hpp"
#include "px4/bridge.hpp"
#include "px4/setpoint.hpp"
#include "px4/validate.hpp"
#include "util/clock.hpp"

using namespace dg;
namespace S = px4_msgs::msg::VehicleStatus_Constants;
namespace K = px4_msgs::msg::VehicleCommand_Constants;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// Along ENU x at 1 m/s from (0, 0, 1), starting at t0_ns, for `seconds`.
traj::Trajectory line(std::int64_t t0_ns, double seconds = 10) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
  c(0, 2) = 1;
  c(1, 0) = 1;
  return traj::Trajectory(t0_ns, Eigen::VectorXd::Constant(1, seconds), c);
}

sim::Vehicle ideal_vehicle(const Eigen::Vector3d& at) {
  sim::VehicleParams p;
  p.model = sim::VehicleParams::Model::Ideal;
  p.omega = 4;
  p.zeta = 0.8;
  p.lag = 0;
  p.step = 0.005;
  return sim::Vehicle(at, 0, p);
}

const params::Params& shipped() { return params::defaults(); }

}  // namespace

TEST(Px4Setpoint, FollowingAPlanSetsPositionVelocityAndAccelerationInNed) {
  const auto s = px4::follow(line(0), 500 * kMs, 0.0, 42);
  EXPECT_EQ(s.timestamp(), 42u);
  // ENU (0.5, 0, 1) is NED (0, 0.5, -1); 1 m/s east is NED y.
  EXPECT_FLOAT_EQ(s.position()[0], 0);
  EXPECT_FLOAT_EQ(s.position()[1], 0.5f);
  EXPECT_FLOAT_EQ(s.position()[2], -1);
  EXPECT_FLOAT_EQ(s.velocity()[1], 1);
  for (float a : s.acceleration()) EXPECT_FLOAT_EQ(a, 0);
  for (float j : s.jerk()) EXPECT_TRUE(std::isnan(j)) << "jerk is only logged by PX4: not given";
  EXPECT_NEAR(s.yaw(), M_PI / 2, 1e-6) << "ENU yaw 0 (east) is NED yaw pi/2";
  EXPECT_TRUE(std::isnan(s.yawspeed()));
  // Past its end and before its start the plan is clamped into its span.
  EXPECT_FLOAT_EQ(px4::follow(line(0, 2), 5000 * kMs, 0.0, 0).position()[1], 2.0f);
  EXPECT_FLOAT_EQ(px4::follow(line(1000 * kMs), 0, 0.0, 0).position()[1], 0.0f);
  EXPECT_EQ(px4::problem(s), "");
}

TEST(Px4Setpoint, HoldingStopsAtThePointAndLeavesTheAccelerationToPx4) {
  const auto s = px4::hold({1, 2, 3}, M_PI / 2, 7);
  EXPECT_FLOAT_EQ(s.position()[0], 2);
  EXPECT_FLOAT_EQ(s.position()[1], 1);
  EXPECT_FLOAT_EQ(s.position()[2], -3);
  for (float v : s.velocity()) EXPECT_FLOAT_EQ(v, 0);
  for (float a : s.acceleration()) EXPECT_TRUE(std::isnan(a));
  EXPECT_NEAR(s.yaw(), 0.0, 1e-6) << "ENU north is NED yaw 0";
  EXPECT_EQ(px4::problem(s), "") << "NaN is 'not controlled', not invalid";
}

TEST(Px4Setpoint, CommandsAndTheHeartbeatCarryPx4sCodes) {
  auto c = px4::command(px4::Command::Offboard, 4, 9);
  EXPECT_EQ(c.command(), K::VEHICLE_CMD_DO_SET_MODE);
  EXPECT_EQ(c.param1(), 1.0f);
  EXPECT_EQ(c.param2(), 6.0f);
  EXPECT_EQ(c.target_system(), 4);
  EXPECT_TRUE(c.from_external());
  c = px4::command(px4::Command::Hold, 4, 9);
  EXPECT_EQ(c.param2(), 4.0f);
  EXPECT_EQ(c.param3(), 3.0f);
  c = px4::command(px4::Command::Arm, 4, 9);
  EXPECT_EQ(c.command(), K::VEHICLE_CMD_COMPONENT_ARM_DISARM);
  EXPECT_EQ(c.param1(), 1.0f);
  EXPECT_EQ(px4::command(px4::Command::Land, 4, 9).command(), K::VEHICLE_CMD_NAV_LAND);
  const auto h = px4::heartbeat(9);
  EXPECT_TRUE(h.position() && h.velocity() && h.acceleration());
  EXPECT_FALSE(h.attitude() || h.body_rate() || h.thrust_and_torque() || h.direct_actuator());
}

TEST(Px4Validate, RefusesWhatTheEmulatedPx4CannotFly) {
  auto s = px4::hold({0, 0, 1}, 0, 0);
  s.velocity({std::numeric_limits<float>::infinity(), 0, 0});
  EXPECT_NE(px4::problem(s), "");
  s = px4::hold({0, 0, 1}, 0, 0);
  s.yaw(7.0f);
  EXPECT_NE(px4::problem(s), "");
  auto h = px4::heartbeat(0);
  h.attitude(true);
  EXPECT_NE(px4::problem(h), "");
  px4_msgs::msg::VehicleCommand c;
  c.command(511);
  EXPECT_NE(px4::problem(c), "");
  px4_msgs::msg::VehicleStatus st;
  st.arming_state(0);
  EXPECT_NE(px4::problem(st), "");
}

TEST(Px4Autopilot, OffboardIsRefusedWithoutAHeartbeatAndAcceptedAfterASecondOfIt) {
  sim::Vehicle v = ideal_vehicle({0, 0, 1});
  px4::Autopilot pilot(v, 3, 0.0, shipped().px4_autopilot);
  EXPECT_FALSE(pilot.armed());
  EXPECT_EQ(pilot.nav_state(), S::NAVIGATION_STATE_AUTO_LOITER);
  std::string why;
  EXPECT_EQ(pilot.on_command(px4::command(px4::Command::Offboard, 3, 0), 0, &why), px4::Autopilot::Answer::Denied);
  EXPECT_NE(why.find("heartbeat"), std::string::npos);
  // At 2 Hz exactly is not above 2 Hz.
  for (std::int64_t t = 0; t <= 2000 * kMs; t += 500 * kMs) pilot.on_heartbeat(t);
  EXPECT_FALSE(pilot.heartbeat_ok(2000 * kMs));
  // A command for another vehicle is not its own.
  EXPECT_EQ(pilot.on_command(px4::command(px4::Command::Offboard, 4, 0), 2000 * kMs), px4::Autopilot::Answer::NotForUs);
  // 50 Hz for a second.
  for (std::int64_t t = 2000 * kMs; t <= 3000 * kMs; t += 20 * kMs) pilot.on_heartbeat(t);
  EXPECT_EQ(pilot.on_command(px4::command(px4::Command::Offboard, 3, 0), 3000 * kMs), px4::Autopilot::Answer::Accepted);
  EXPECT_EQ(pilot.nav_state(), S::NAVIGATION_STATE_OFFBOARD);
  EXPECT_EQ(pilot.on_command(px4::command(px4::Command::Arm, 3, 0), 3000 * kMs), px4::Autopilot::Answer::Accepted);
  EXPECT_TRUE(pilot.armed());
  EXPECT_EQ(pilot.status().system_id(), 3);
  // In the air a disarm is refused unless forced.
  auto disarm = px4::command(px4::Command::Arm, 3, 0);
  disarm.param1(0);
  EXPECT_EQ(pilot.on_command(disarm, 3000 * kMs), px4::Autopilot::Answer::Denied);
}

TEST(Px4Autopilot, AStoppedHeartbeatFailsSafeToHoldWhereItBelievesItIs) {
  sim::Vehicle v = ideal_vehicle({0, 0, 1});
  px4::Autopilot pilot(v, 1, 0.0, shipped().px4_autopilot);
  std::int64_t t = 0;
  for (; t <= 1200 * kMs; t += 20 * kMs) pilot.on_heartbeat(t);
  t -= 20 * kMs;
  ASSERT_EQ(pilot.on_command(px4::command(px4::Command::Offboard, 1, 0), t), px4::Autopilot::Answer::Accepted);
  ASSERT_EQ(pilot.on_command(px4::command(px4::Command::Arm, 1, 0), t), px4::Autopilot::Answer::Accepted);
  // Setpoints east at 1 m/s, with the heartbeat, for a second: it flies them.
  for (; t <= 2200 * kMs; t += 20 * kMs) {
    pilot.on_heartbeat(t);
    pilot.on_setpoint(px4::follow(line(1200 * kMs), t, 0.0, 0), t);
    pilot.advance(t);
  }
  EXPECT_NEAR(v.state().p.x(), 1.0, 0.03);
  // The heartbeat stops (the setpoints go on): past COM_OF_LOSS_T it fails safe to hold.
  const std::int64_t last_heartbeat = t - 20 * kMs;
  for (; t <= 4000 * kMs; t += 20 * kMs) {
    pilot.on_setpoint(px4::follow(line(1200 * kMs), t, 0.0, 0), t);
    pilot.advance(t);
    if (t - last_heartbeat <= 1000 * kMs) {
      EXPECT_EQ(pilot.nav_state(), S::NAVIGATION_STATE_OFFBOARD) << t;
    }
  }
  EXPECT_EQ(pilot.nav_state(), S::NAVIGATION_STATE_AUTO_LOITER);
  EXPECT_TRUE(pilot.failsafe());
  EXPECT_TRUE(pilot.status().failsafe());
  EXPECT_EQ(pilot.status().nav_state_user_intention(), S::NAVIGATION_STATE_OFFBOARD);
  EXPECT_EQ(pilot.stats().failsafes, 1u);
  // It held where it was when the heartbeat was lost, ignoring the setpoints.
  EXPECT_NEAR(v.state().p.x(), 2.0, 0.05);
  // Arming checks: a failsafe refuses it; asking for hold clears it.
  ASSERT_EQ(pilot.on_command(px4::command(px4::Command::Hold, 1, 0), t), px4::Autopilot::Answer::Accepted);
  EXPECT_FALSE(pilot.failsafe());
}

TEST(Px4Autopilot, LandingDescendsToTheGroundAndDisarms) {
  sim::Vehicle v = ideal_vehicle({0, 0, 1.4});
  const auto& p = shipped().px4_autopilot;
  px4::Autopilot pilot(v, 1, 0.0, p);
  EXPECT_EQ(pilot.on_command(px4::command(px4::Command::Arm, 1, 0), 0), px4::Autopilot::Answer::Accepted);
  ASSERT_EQ(pilot.on_command(px4::command(px4::Command::Land, 1, 0), 0), px4::Autopilot::Answer::Accepted);
  for (std::int64_t t = 0; t <= util::to_ns(1.4 / p.land_speed + 0.5); t += 20 * kMs) pilot.advance(t);
  EXPECT_NEAR(v.state().p.z(), 0.0, 0.02);
  EXPECT_FALSE(pilot.armed());
}

// The bridge flying the emulated PX4, each tick delivered at once.
struct Lockstep {
  sim::Vehicle vehicle = ideal_vehicle({0, 0, 1});
  px4::Autopilot pilot{vehicle, 2, 0.0, shipped().px4_autopilot};
  px4::Bridge bridge{shipped().px4_bridge, 2, px4::Command::Hold};
  std::int64_t t = 0;
  std::optional<std::string> left;
  std::uint64_t heartbeats_after_leaving = 0;

  void tick() {
    pilot.advance(t);
    const auto o = pilot.odometry();
    bridge.on_odometry(px4::to_world(o), o.timestamp(), t);
    bridge.on_status(pilot.status(), t);
    const px4::BridgeOutput out = bridge.tick(t);
    for (const auto& c : out.commands) pilot.on_command(c, t);
    if (out.heartbeat) pilot.on_heartbeat(t);
    if (out.setpoint) pilot.on_setpoint(*out.setpoint, t);
    if (left && out.heartbeat) ++heartbeats_after_leaving;
    if (out.leave) left = out.leave;
    t += 20 * kMs;
  }
  void run_until(std::int64_t end) {
    while (t <= end) tick();
  }
};

TEST(Px4Bridge, StreamsFirstThenEngagesAndFliesThePlan) {
  Lockstep s;
  s.run_until(500 * kMs);
  EXPECT_EQ(s.bridge.phase(), px4::Bridge::Phase::Warming) << "no offboard asked before the stream's warm-up";
  EXPECT_FALSE(s.pilot.armed());
  s.run_until(1500 * kMs);
  EXPECT_EQ(s.bridge.phase(), px4::Bridge::Phase::Engaged);
  EXPECT_TRUE(s.pilot.armed());
  EXPECT_EQ(s.pilot.nav_state(), S::NAVIGATION_STATE_OFFBOARD);
  EXPECT_EQ(s.pilot.stats().refused, 0u) << "PX4 was asked only once its rules allowed it";
  // A plan from (0, 0, 1) east: the drone follows it.
  s.bridge.on_plan(line(s.t), s.t);
  const std::int64_t t0 = s.t;
  for (int i = 0; i < 10; ++i) {
    s.bridge.on_plan(line(t0), s.t);  // renewed as an agent does, 5 Hz
    s.run_until(s.t + 200 * kMs);
  }
  EXPECT_FALSE(s.bridge.holding());
  EXPECT_NEAR(s.vehicle.state().p.x(), 1e-9 * static_cast<double>(s.t - t0), 0.1);
  EXPECT_FALSE(s.bridge.stats().plan_wait_ms.empty());
  // The agent stops: within the plan timeout and a tick the drone holds, and stays put.
  const std::int64_t stopped = s.t;
  s.run_until(stopped + util::to_ns(shipped().px4_bridge.plan_timeout_s) + 40 * kMs);
  EXPECT_TRUE(s.bridge.holding());
  const double x = s.vehicle.state().p.x();
  s.run_until(s.t + 1000 * kMs);
  EXPECT_NEAR(s.vehicle.state().p.x(), x, 0.05);
  EXPECT_EQ(s.bridge.stats().holds, 1u);
  EXPECT_EQ(s.bridge.phase(), px4::Bridge::Phase::Engaged) << "holding is not leaving: the agent may come back";
  EXPECT_LT(s.pilot.stats().max_heartbeat_gap_s, 0.025);
}

TEST(Px4Bridge, APx4ThatLeavesOffboardTakesTheDroneOutOfTheSwarmAndTheBridgeStops) {
  Lockstep s;
  s.run_until(2000 * kMs);
  ASSERT_EQ(s.bridge.phase(), px4::Bridge::Phase::Engaged);
  // The pilot switches to hold.
  ASSERT_EQ(s.pilot.on_command(px4::command(px4::Command::Hold, 2, 0), s.t), px4::Autopilot::Answer::Accepted);
  s.tick();
  ASSERT_TRUE(s.left);
  EXPECT_NE(s.left->find("left offboard for hold"), std::string::npos) << *s.left;
  EXPECT_EQ(s.bridge.phase(), px4::Bridge::Phase::Left);
  s.run_until(s.t + 1000 * kMs);
  EXPECT_EQ(s.heartbeats_after_leaving, 0u) << "the bridge commands nothing once the drone left";
  EXPECT_EQ(s.pilot.nav_state(), S::NAVIGATION_STATE_AUTO_LOITER);
}

TEST(Px4Bridge, TheSwarmsLeaveHandsPx4BackToHold) {
  Lockstep s;
  s.run_until(2000 * kMs);
  ASSERT_EQ(s.bridge.phase(), px4::Bridge::Phase::Engaged);
  s.bridge.on_swarm_leave();
  s.tick();
  EXPECT_EQ(s.bridge.phase(), px4::Bridge::Phase::Left);
  EXPECT_FALSE(s.left) << "its LEAVE is someone else's: no second one";
  EXPECT_EQ(s.pilot.nav_state(), S::NAVIGATION_STATE_AUTO_LOITER);
  EXPECT_FALSE(s.pilot.failsafe());
}

TEST(Px4Bridge, ASilentPx4IsGone) {
  Lockstep s;
  s.run_until(2000 * kMs);
  ASSERT_EQ(s.bridge.phase(), px4::Bridge::Phase::Engaged);
  px4::BridgeOutput out;
  for (std::int64_t t = s.t; !out.leave && t < s.t + 3000 * kMs; t += 20 * kMs) out = s.bridge.tick(t);
  ASSERT_TRUE(out.leave);
  EXPECT_NE(out.leave->find("silent"), std::string::npos) << *out.leave;
}
