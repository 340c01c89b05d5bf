// Every message type survives CDR serialization unchanged, and validation rejects what would hurt a
// receiver: non-finite numbers, sizes that do not match, oversize samples, ids out of range.
#include <gtest/gtest.h>

#include <limits>

#include "AgentTrajectoryPubSubTypes.h"
#include "DvsTrajectoryPubSubTypes.h"
#include "FormationAssignmentPubSubTypes.h"
#include "FormationShapePubSubTypes.h"
#include "MissionGoalPubSubTypes.h"
#include "OccupancyMapPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "PointCloudPubSubTypes.h"
#include "SwarmEventPubSubTypes.h"
#include "msgs/validate.hpp"
#include "samples.hpp"

using namespace dg;
namespace t = dg::test;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class PubSub, class M>
M round_trip(const M& in) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<M*>(&in))());
  EXPECT_TRUE(type.serialize(const_cast<M*>(&in), &payload));
  M out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(Messages, RoundTripEveryType) {
  EXPECT_EQ(round_trip<msg::OdometryPubSubType>(t::odometry(1)), t::odometry(1));
  EXPECT_EQ(round_trip<msg::PointCloudPubSubType>(t::cloud(1, 2000)), t::cloud(1, 2000));
  EXPECT_EQ(round_trip<msg::AgentTrajectoryPubSubType>(t::agent_trajectory(1, 64)), t::agent_trajectory(1, 64));
  EXPECT_EQ(round_trip<msg::DvsTrajectoryPubSubType>(t::dvs_trajectory(1, 64)), t::dvs_trajectory(1, 64));
  EXPECT_EQ(round_trip<msg::OccupancyMapPubSubType>(t::occupancy_map(1)), t::occupancy_map(1));
  EXPECT_EQ(round_trip<msg::SwarmEventPubSubType>(t::join_event(1)), t::join_event(1));
  EXPECT_EQ(round_trip<msg::FormationShapePubSubType>(t::shape(1)), t::shape(1));
  EXPECT_EQ(round_trip<msg::FormationAssignmentPubSubType>(t::assignment(1, 1024)), t::assignment(1, 1024));
  EXPECT_EQ(round_trip<msg::MissionGoalPubSubType>(t::goal(1)), t::goal(1));
  // A changed field must show, or the comparisons above prove nothing.
  auto changed = t::goal(1);
  changed.v_max(3.0);
  EXPECT_NE(round_trip<msg::MissionGoalPubSubType>(changed), t::goal(1));
}

TEST(Messages, TruncatedPayloadIsRejectedNotCrashing) {
  msg::PointCloudPubSubType type;
  auto in = t::cloud(0, 100);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&in)());
  ASSERT_TRUE(type.serialize(&in, &payload));
  payload.length /= 2;
  msg::PointCloud out;
  EXPECT_FALSE(type.deserialize(&payload, &out));
}

TEST(Validate, SamplesAreValid) {
  EXPECT_EQ(msgs::validate(t::odometry()), "");
  EXPECT_EQ(msgs::validate(t::cloud()), "");
  EXPECT_EQ(msgs::validate(t::agent_trajectory()), "");
  EXPECT_EQ(msgs::validate(t::dvs_trajectory()), "");
  EXPECT_EQ(msgs::validate(t::occupancy_map()), "");
  EXPECT_EQ(msgs::validate(t::join_event()), "");
  EXPECT_EQ(msgs::validate(t::shape()), "");
  EXPECT_EQ(msgs::validate(t::assignment()), "");
  EXPECT_EQ(msgs::validate(t::goal()), "");
}

// The reason names the field, so a person reading the warning can find the sender's bug.
#define EXPECT_REJECTED(sample, field)                    \
  do {                                                    \
    const std::string why = msgs::validate(sample);       \
    EXPECT_NE(why.find(field), std::string::npos) << why; \
  } while (0)

TEST(Validate, RejectsNonFiniteNumbers) {
  auto odom = t::odometry();
  odom.velocity().y(kNaN);
  EXPECT_REJECTED(odom, "velocity.y");
  auto cloud = t::cloud();
  cloud.points()[42].z(std::numeric_limits<float>::infinity());
  EXPECT_REJECTED(cloud, "points[42]");
  auto traj = t::agent_trajectory();
  traj.coeffs()[7] = kNaN;
  EXPECT_REJECTED(traj, "coeffs[7]");
  auto dvs = t::dvs_trajectory();
  dvs.durations()[1] = kNaN;
  EXPECT_REJECTED(dvs, "durations[1]");
  auto join = t::join_event();
  join.positions()[1].x(kNaN);
  EXPECT_REJECTED(join, "positions[1].x");
  auto shape = t::shape();
  shape.layers()[0].holes()[0].points()[2].y(kNaN);
  EXPECT_REJECTED(shape, "layers[0].holes[0][2].y");
  auto assignment = t::assignment();
  assignment.slots()[3].offset().z(kNaN);
  EXPECT_REJECTED(assignment, "slots[3].offset.z");
  assignment = t::assignment();
  assignment.r(kNaN);
  EXPECT_REJECTED(assignment, "r0, r");
  auto goal = t::goal();
  goal.position().x(kNaN);
  EXPECT_REJECTED(goal, "position.x");
  auto map = t::occupancy_map();
  map.resolution(kNaN);
  EXPECT_REJECTED(map, "resolution");
}

TEST(Validate, RejectsMismatchedSizes) {
  auto traj = t::agent_trajectory(0, 4);
  traj.coeffs().pop_back();
  EXPECT_REJECTED(traj, "expected 72");
  auto dvs = t::dvs_trajectory(0, 3);
  dvs.durations().push_back(1.0);
  EXPECT_REJECTED(dvs, "expected 120");
  auto join = t::join_event();
  join.positions().pop_back();
  EXPECT_REJECTED(join, "one position per agent");
  auto leave = t::join_event();
  leave.kind(msg::LEAVE);
  EXPECT_REJECTED(leave, "LEAVE carries no positions");
  leave.positions().clear();
  EXPECT_EQ(msgs::validate(leave), "");
  auto shape = t::shape();
  shape.layers()[0].outer().points().resize(2);
  EXPECT_REJECTED(shape, "layers[0].outer needs 3");
}

TEST(Validate, RejectsOversizeAndOutOfRange) {
  EXPECT_EQ(msgs::validate(t::cloud(0, msg::MAX_CLOUD_POINTS)), "");
  EXPECT_REJECTED(t::cloud(0, msg::MAX_CLOUD_POINTS + 1), "more than 2000");
  EXPECT_EQ(msgs::validate(t::agent_trajectory(0, msg::MAX_TRAJ_PIECES)), "");
  EXPECT_REJECTED(t::agent_trajectory(0, msg::MAX_TRAJ_PIECES + 1), "more than 64 pieces");
  auto odom = t::odometry();
  odom.agent(msg::MAX_AGENT_ID + 1);
  EXPECT_REJECTED(odom, "agent = 4096");
  auto join = t::join_event();
  join.agents()[1] = join.agents()[0];
  EXPECT_REJECTED(join, "listed twice");
  auto assignment = t::assignment();
  assignment.slots()[2].agent(assignment.slots()[1].agent());
  EXPECT_REJECTED(assignment, "has two slots");
  auto traj = t::agent_trajectory();
  traj.durations()[0] = 0.0;
  EXPECT_REJECTED(traj, "durations[0] must be finite and > 0");
  auto goal = t::goal();
  goal.header().seq(0);
  EXPECT_REJECTED(goal, "header.seq");
  goal = t::goal();
  goal.a_max(-1);
  EXPECT_REJECTED(goal, "a_max");
  auto map = t::occupancy_map();
  map.max().z(-1);
  EXPECT_REJECTED(map, "min must be below max");
}

// metrics.json counts refused samples by these classes of reason.
TEST(Validate, SaysTheClassOfEachReason) {
  const auto why = [](const auto& m) {
    msgs::Invalid kind = msgs::Invalid::Malformed;
    msgs::validate(m, &kind);
    return std::string(msgs::name(kind));
  };
  EXPECT_EQ(why(t::goal()), "valid");
  auto goal = t::goal();
  goal.position().y(-1e300);
  EXPECT_EQ(why(goal), "beyond a limit");
  goal.position().y(std::nan(""));
  EXPECT_EQ(why(goal), "not finite");
  auto odom = t::odometry();
  odom.agent(msg::MAX_AGENT_ID + 1);
  EXPECT_EQ(why(odom), "bad id");
  auto traj = t::agent_trajectory();
  traj.durations()[0] = 0.0;
  EXPECT_EQ(why(traj), "malformed");
}
