// PX4's frames, topic names and boot clock against hand-worked cases (docs/px4.md).
#include <gtest/gtest.h>

#include <cmath>

#include "px4/clock.hpp"
#include "px4/frames.hpp"
#include "px4/names.hpp"

using namespace dg;
namespace C = px4_msgs::msg::VehicleOdometry_Constants;

namespace {

constexpr double kTol = 1e-6;

px4_msgs::msg::VehicleOdometry odometry(std::uint8_t pose_frame, std::array<float, 3> p, std::array<float, 4> q,
                                        std::uint8_t velocity_frame, std::array<float, 3> v) {
  px4_msgs::msg::VehicleOdometry m;
  m.timestamp(2'000'000);
  m.timestamp_sample(1'990'000);
  m.pose_frame(pose_frame);
  m.position(p);
  m.q(q);
  m.velocity_frame(velocity_frame);
  m.velocity(v);
  return m;
}

// A heading about NED's z (down) as PX4's q, w x y z.
std::array<float, 4> yaw_ned(double yaw) {
  return {static_cast<float>(std::cos(yaw / 2)), 0.0f, 0.0f, static_cast<float>(std::sin(yaw / 2))};
}

}  // namespace

TEST(Px4Frames, NedIsEnuWithXAndYSwappedAndZTurnedOver) {
  EXPECT_TRUE(px4::ned_to_enu({1, 2, 3}).isApprox(Eigen::Vector3d(2, 1, -3)));
  EXPECT_TRUE(px4::enu_to_ned({2, 1, -3}).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(px4::frd_to_flu({1, 2, 3}).isApprox(Eigen::Vector3d(1, -2, -3)));
}

TEST(Px4Frames, HeadingsNorthIsAQuarterTurnInEnuAndEastIsZero) {
  // PX4's identity attitude faces north: in ENU that is +y, yaw pi/2.
  EXPECT_NEAR(px4::yaw_of(px4::ned_frd_to_enu_flu(Eigen::Quaterniond::Identity())), M_PI / 2, kTol);
  // A quarter turn clockwise from north (seen from above) faces east: ENU yaw 0.
  const auto q = yaw_ned(M_PI / 2);
  EXPECT_NEAR(px4::yaw_of(px4::ned_frd_to_enu_flu(Eigen::Quaterniond(q[0], q[1], q[2], q[3]))), 0.0, 1e-6);
  EXPECT_NEAR(px4::yaw_enu_to_ned(0.0), M_PI / 2, kTol);
  EXPECT_NEAR(px4::yaw_enu_to_ned(M_PI / 2), 0.0, kTol);
  EXPECT_NEAR(px4::yaw_enu_to_ned(M_PI), -M_PI / 2, kTol);
  EXPECT_NEAR(px4::yaw_enu_to_ned(-M_PI / 2), M_PI, kTol);  // (-pi, pi]: pi, not -pi
  EXPECT_NEAR(px4::yaw_ned_to_enu(px4::yaw_enu_to_ned(0.3)), 0.3, kTol);
}

TEST(Px4Frames, OdometryInNedBecomesTheWorldsEnu) {
  // 3 m north, 4 m east, 5 m up, flying north at 2 m/s and climbing at 1, facing east.
  const auto m = odometry(C::POSE_FRAME_NED, {3, 4, -5}, yaw_ned(M_PI / 2), C::VELOCITY_FRAME_NED, {2, 0, -1});
  ASSERT_EQ(px4::problem(m), "");
  const px4::WorldPose w = px4::to_world(m);
  EXPECT_TRUE(w.p.isApprox(Eigen::Vector3d(4, 3, 5), 1e-6));
  EXPECT_TRUE(w.v.isApprox(Eigen::Vector3d(0, 2, 1), 1e-6));
  EXPECT_NEAR(w.yaw, 0.0, 1e-6);
  EXPECT_EQ(w.sample_us, 1'990'000u);
}

TEST(Px4Frames, ABodyVelocityIsTurnedByTheAttitude) {
  // Facing east, 1 m/s forward and 0.5 m/s to the right (south) in FRD: ENU (1, -0.5, 0).
  const auto m = odometry(C::POSE_FRAME_NED, {0, 0, 0}, yaw_ned(M_PI / 2), C::VELOCITY_FRAME_BODY_FRD, {1, 0.5, 0});
  ASSERT_EQ(px4::problem(m), "");
  EXPECT_TRUE(px4::to_world(m).v.isApprox(Eigen::Vector3d(1, -0.5, 0), 1e-6));
}

TEST(Px4Frames, AnFrdWorldBecomesItsFluTwin) {
  const auto m = odometry(C::POSE_FRAME_FRD, {1, 2, -3}, yaw_ned(0), C::VELOCITY_FRAME_FRD, {1, 1, 0});
  ASSERT_EQ(px4::problem(m), "");
  const px4::WorldPose w = px4::to_world(m);
  EXPECT_TRUE(w.p.isApprox(Eigen::Vector3d(1, -2, 3), 1e-6));
  EXPECT_TRUE(w.v.isApprox(Eigen::Vector3d(1, -1, 0), 1e-6));
  EXPECT_NEAR(w.yaw, 0.0, 1e-6);  // facing the frame's x
}

TEST(Px4Frames, WhatCannotBeTakenIsRefusedWithAReason) {
  const auto ok = odometry(C::POSE_FRAME_NED, {0, 0, 0}, yaw_ned(0), C::VELOCITY_FRAME_NED, {0, 0, 0});
  auto m = ok;
  m.pose_frame(C::POSE_FRAME_UNKNOWN);
  EXPECT_NE(px4::problem(m).find("pose_frame"), std::string::npos);
  m = ok;
  m.velocity_frame(C::VELOCITY_FRAME_FRD);  // another world frame than the pose's
  EXPECT_NE(px4::problem(m).find("velocity_frame"), std::string::npos);
  m = ok;
  m.position({std::nanf(""), 0, 0});  // PX4's "invalid"
  EXPECT_NE(px4::problem(m).find("position"), std::string::npos);
  m = ok;
  m.q({std::nanf(""), 0, 0, 0});
  EXPECT_NE(px4::problem(m).find("attitude"), std::string::npos);
  m = ok;
  m.q({0.5f, 0, 0, 0});
  EXPECT_NE(px4::problem(m).find("unit"), std::string::npos);
  m = ok;
  m.position({5000, 0, 0});
  EXPECT_NE(px4::problem(m).find("limit"), std::string::npos);
}

TEST(Px4Frames, TheEmulatedPx4sOdometryReadsBackAsItsPose) {
  const px4::WorldPose pose{{1, -2, 3}, {0.5, 0.25, -0.1}, 2.0, 123'456};
  const auto m = px4::from_world(pose);
  ASSERT_EQ(px4::problem(m), "");
  const px4::WorldPose back = px4::to_world(m);
  EXPECT_TRUE(back.p.isApprox(pose.p, 1e-6));
  EXPECT_TRUE(back.v.isApprox(pose.v, 1e-6));
  EXPECT_NEAR(back.yaw, 2.0, 1e-6);
  EXPECT_EQ(back.sample_us, 123'456u);
}

TEST(Px4Names, TopicsAndTypesAsPx4sClientNamesThem) {
  auto n = px4::wire_name("px4_3", px4::Stream::Status);
  EXPECT_EQ(n.topic, "rt/px4_3/fmu/out/vehicle_status_v1");  // VehicleStatus is version 1 in v1.16
  EXPECT_EQ(n.type, "px4_msgs::msg::dds_::VehicleStatus_");
  n = px4::wire_name("", px4::Stream::Setpoint);
  EXPECT_EQ(n.topic, "rt/fmu/in/trajectory_setpoint");
  EXPECT_EQ(n.type, "px4_msgs::msg::dds_::TrajectorySetpoint_");
  EXPECT_EQ(px4::wire_name("px4_3", px4::Stream::Odometry).topic, "rt/px4_3/fmu/out/vehicle_odometry");
  EXPECT_EQ(px4::wire_name("px4_3", px4::Stream::Heartbeat).topic, "rt/px4_3/fmu/in/offboard_control_mode");
  EXPECT_EQ(px4::wire_name("px4_3", px4::Stream::Command).topic, "rt/px4_3/fmu/in/vehicle_command");
  EXPECT_THROW(px4::wire_name("px4/3", px4::Stream::Status), std::invalid_argument);
  EXPECT_THROW(px4::wire_name("3px4", px4::Stream::Status), std::invalid_argument);
  EXPECT_EQ(px4::px4_namespace("px4_{id}", 3), "px4_3");
  EXPECT_EQ(px4::px4_namespace("uav", 3), "uav");
}

TEST(Px4Clock, TheFastestDeliveryOfTheWindowMapsBootTimeToMissionTime) {
  px4::BootClock clock(5.0);
  EXPECT_FALSE(clock.synced());
  clock.observe(1'000'000, 5'000'000'000);  // offset 4 s
  clock.observe(2'000'000, 6'300'000'000);  // 0.3 s late: the map stays
  ASSERT_TRUE(clock.synced());
  EXPECT_EQ(clock.to_mission_ns(3'000'000), 7'000'000'000);
  EXPECT_EQ(clock.to_px4_us(7'000'000'000), 3'000'000u);
  EXPECT_EQ(clock.to_px4_us(0), 0u);  // before PX4's boot
  // Past the window the late sample's offset is all there is.
  clock.observe(9'000'000, 13'300'000'000);
  EXPECT_EQ(clock.to_mission_ns(9'000'000), 13'300'000'000);
  // A reboot: its clock starts again.
  clock.observe(10'000, 14'000'000'000);
  EXPECT_EQ(clock.to_mission_ns(10'000), 14'000'000'000);
}
