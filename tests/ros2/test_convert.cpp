// The ROS 2 messages dg-ros2 publishes: frames, stamps, Odometry's body-frame twist, Path timing,
// the PointCloud2 layout and the formation's markers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "Odometry.h"
#include "ros2/convert.hpp"

using namespace dg;

TEST(Ros2Convert, MissionTimeAsSecondsAndNanoseconds) {
  const auto t = ros2::to_time(1'700'000'123'456'789'012LL);
  EXPECT_EQ(t.sec(), 1'700'000'123);
  EXPECT_EQ(t.nanosec(), 456'789'012u);
  const auto before_zero = ros2::to_time(-1);  // -1 ns is -1 s + 999999999 ns
  EXPECT_EQ(before_zero.sec(), -1);
  EXPECT_EQ(before_zero.nanosec(), 999'999'999u);
  EXPECT_EQ(ros2::to_time(0).sec(), 0);
  EXPECT_THROW(ros2::to_time(3'000'000'000LL * 1'000'000'000LL), std::out_of_range);
}

TEST(Ros2Convert, OdometryInWorldWithTheTwistInTheDronesFrame) {
  msg::Odometry m;
  m.agent(7);
  m.header().stamp_ns(2'500'000'000LL);
  m.position().x(1.0);
  m.position().y(-2.0);
  m.position().z(3.0);
  m.velocity().x(1.0);
  m.velocity().z(0.5);
  m.yaw(M_PI / 2);
  const auto o = ros2::to_odometry(m);
  EXPECT_EQ(o.header().frame_id(), "world");
  EXPECT_EQ(o.child_frame_id(), "drone_7");
  EXPECT_EQ(o.header().stamp().sec(), 2);
  EXPECT_EQ(o.header().stamp().nanosec(), 500'000'000u);
  const auto& p = o.pose().pose();
  EXPECT_DOUBLE_EQ(p.position().x(), 1.0);
  EXPECT_DOUBLE_EQ(p.position().y(), -2.0);
  EXPECT_DOUBLE_EQ(p.position().z(), 3.0);
  EXPECT_NEAR(p.orientation().z(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(p.orientation().w(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(p.orientation().x(), 0.0);
  const auto& v = o.twist().twist().linear();
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), -1.0, 1e-12);  // world +x is the drone's right when it heads +y
  EXPECT_DOUBLE_EQ(v.z(), 0.5);
  for (double c : o.pose().covariance()) EXPECT_EQ(c, 0.0);
}

TEST(Ros2Convert, PathSamplesThePlanWithEachPoseAtItsTime) {
  Eigen::VectorXd durations(2);
  durations << 1.0, 1.0;
  Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(12, 3);
  coeffs(1, 0) = 1.0;  // x = s on piece 0
  coeffs(6, 0) = 1.0;  // x = 1 + s on piece 1
  coeffs(7, 0) = 1.0;
  const traj::Trajectory plan(10'000'000'000LL, durations, coeffs);
  const auto path = ros2::to_path(plan, 5);
  EXPECT_EQ(path.header().frame_id(), "world");
  EXPECT_EQ(path.header().stamp().sec(), 10);
  ASSERT_EQ(path.poses().size(), 5u);
  for (int i = 0; i < 5; ++i) {
    const auto& ps = path.poses()[i];
    EXPECT_EQ(ps.header().frame_id(), "world");
    EXPECT_EQ(ps.header().stamp().sec(), 10 + i / 2);
    EXPECT_EQ(ps.header().stamp().nanosec(), i % 2 ? 500'000'000u : 0u);
    EXPECT_NEAR(ps.pose().position().x(), 0.5 * i, 1e-12);
    EXPECT_EQ(ps.pose().orientation().w(), 1.0);
  }
  EXPECT_THROW(ros2::to_path(traj::Trajectory(), 5), std::invalid_argument);
}

TEST(Ros2Convert, PointCloud2IsXyzFloat32TwelveBytesAPoint) {
  const std::vector<Eigen::Vector3d> points = {{1.0, 2.0, 3.0}, {-0.5, 0.25, 8.0}};
  const auto c = ros2::to_cloud(points, 1'000'000'001LL);
  EXPECT_EQ(c.header().frame_id(), "world");
  EXPECT_EQ(c.header().stamp().nanosec(), 1u);
  EXPECT_EQ(c.height(), 1u);
  EXPECT_EQ(c.width(), 2u);
  ASSERT_EQ(c.fields().size(), 3u);
  const char* names[] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.fields()[i].name(), names[i]);
    EXPECT_EQ(c.fields()[i].offset(), 4 * i);
    EXPECT_EQ(c.fields()[i].datatype(), 7);  // FLOAT32
    EXPECT_EQ(c.fields()[i].count(), 1u);
  }
  EXPECT_FALSE(c.is_bigendian());
  EXPECT_EQ(c.point_step(), 12u);
  EXPECT_EQ(c.row_step(), 24u);
  EXPECT_TRUE(c.is_dense());
  ASSERT_EQ(c.data().size(), 24u);
  float second[3];
  std::memcpy(second, c.data().data() + 12, sizeof(second));
  EXPECT_EQ(second[0], -0.5f);
  EXPECT_EQ(second[1], 0.25f);
  EXPECT_EQ(second[2], 8.0f);
  EXPECT_EQ(ros2::to_cloud({}, 0).data().size(), 0u);
}

TEST(Ros2Convert, FormationMarkersPlaceEverySlotOnTheDvs) {
  formation::Dvs dvs;
  dvs.p_W = {10.0, 0.0, 2.0};
  dvs.r = 2.0;
  dvs.alpha = 2.0;
  formation::Assignment a;
  a.r0 = 1.0;
  a.l_s = 0.6;
  a.slots.resize(3);
  a.slots[0].agent = 4;
  a.slots[0].offset = {1.0, 1.0, 0.5};
  a.slots[1].agent = -1;  // unassigned: not shown
  a.slots[1].offset = {0.0, 0.0, 0.0};
  a.slots[2].agent = 9;
  a.slots[2].offset = {-1.0, 0.0, 0.0};
  const auto m = ros2::to_markers(dvs, a, 5'000'000'000LL).markers();
  ASSERT_EQ(m.size(), 5u);  // DELETEALL, centre, extent, two slots
  EXPECT_EQ(m[0].action(), 3);
  EXPECT_EQ(m[1].ns(), "dvs");
  EXPECT_EQ(m[1].pose().position().x(), 10.0);
  EXPECT_EQ(m[2].type(), 3);                // CYLINDER
  EXPECT_DOUBLE_EQ(m[2].scale().x(), 8.0);  // 2 alpha r
  EXPECT_DOUBLE_EQ(m[2].scale().y(), 2.0);  // 2 r / alpha
  EXPECT_EQ(m[3].ns(), "slots");
  EXPECT_EQ(m[3].id(), 4);
  EXPECT_EQ(m[3].type(), 2);  // SPHERE
  // p_W + diag(alpha r / r0, r / (alpha r0), 1) offset
  EXPECT_DOUBLE_EQ(m[3].pose().position().x(), 14.0);
  EXPECT_DOUBLE_EQ(m[3].pose().position().y(), 1.0);
  EXPECT_DOUBLE_EQ(m[3].pose().position().z(), 2.5);
  EXPECT_EQ(m[4].id(), 9);
  for (const auto& k : m) {
    EXPECT_EQ(k.header().frame_id(), "world");
    EXPECT_EQ(k.header().stamp().sec(), 5);
    if (k.action() == 0) {
      EXPECT_GT(k.color().a(), 0.0f);
    }
  }
  EXPECT_EQ(ros2::to_markers(dvs, std::nullopt, 0).markers().size(), 3u);
}
