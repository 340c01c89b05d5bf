// dg-guidance as a separate process: given an assignment, a goal and where the agents are, it
// publishes at about 5 Hz a DVS trajectory built for that assignment, starting where the formation
// is and heading for the goal.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <optional>
#include <thread>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "MissionGoal.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "formation/paas.hpp"
#include "msgs/convert.hpp"
#include "support/child.hpp"
#include "util/process.hpp"

using namespace dg;
using namespace std::chrono_literals;

TEST(GuidanceService, PlansTheDvsFromTheFormationTowardTheGoal) {
  test::private_domain(80);
  test::Child guidance("dg-guidance", {"--log-level", "warn"});
  ASSERT_TRUE(guidance.started());
  dds::Participant node(dds::NodeOptions("test-guidance", msg::SENDER_TEST));
  std::mutex mutex;
  std::vector<msg::DvsTrajectory> plans;
  auto dvs = node.reader(dds::topic::Dvs, [&](const msg::DvsTrajectory& m) {
    std::lock_guard<std::mutex> lock(mutex);
    plans.push_back(m);
  });
  auto events = node.writer(dds::topic::SwarmEvent);
  auto assignments = node.writer(dds::topic::FormationAssignment);
  auto goals = node.writer(dds::topic::MissionGoal);
  ASSERT_TRUE(goals->wait_for_readers(1, 20s));

  // Seven drones hovering in a hexagon around (-5, 0, 1.5), and the goal 10 m ahead.
  const std::vector<int> ids{0, 1, 2, 3, 4, 5, 6};
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < 7; ++i)
    at.push_back(i == 0 ? Eigen::Vector3d(-5, 0, 1.5)
                        : Eigen::Vector3d(-5 + 1.5 * std::cos(i), 1.5 * std::sin(i), 1.5));
  auto a = formation::solve_paas(formation::builtin_shape("hexagon"), ids, at, {{-5, 0, 1.5}, std::nullopt, 1.0});
  a.seq = 7;
  msg::SwarmEvent join;
  msgs::to_msg(formation::SwarmEvent{1, formation::SwarmEvent::Kind::Join, ids, at}, join);
  msg::FormationAssignment am;
  msgs::to_msg(a, am);
  msg::MissionGoal goal;
  goal.position(msgs::to_vec3({5, 0, 1.5}));
  goal.v_max(2.0);
  goal.a_max(7.0);
  ASSERT_TRUE(events->write(join));
  ASSERT_TRUE(assignments->write(am));
  ASSERT_TRUE(goals->write(goal));

  const auto end = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < end) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (plans.size() >= 5) break;
    }
    std::this_thread::sleep_for(20ms);
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GE(plans.size(), 5u) << "no steady stream of DVS plans";
  const auto first = msgs::from_msg(plans.front());
  EXPECT_EQ(plans.front().assignment_seq(), 7u);
  const Eigen::VectorXd s0 = first.position(0.0);
  EXPECT_NEAR(s0(0), -5.0, 0.2);  // starts at the formation's centroid ...
  EXPECT_NEAR(s0(1), 0.0, 0.2);
  EXPECT_NEAR(s0(4), 1.0, 1e-6);  // ... undeformed
  const Eigen::VectorXd s_end = first.position(first.duration());
  EXPECT_GT(s_end(0), s0(0) + 1.0);  // and moves toward the goal
  // Each plan starts in the future, on the plan before it: the agents see no jump at a handover.
  for (std::size_t k = 1; k < plans.size(); ++k) {
    const auto before = msgs::from_msg(plans[k - 1]), next = msgs::from_msg(plans[k]);
    EXPECT_GT(next.t0_ns(), before.t0_ns());
    const Eigen::VectorXd on_before = before.position(before.local_time(next.t0_ns()));
    EXPECT_LT((next.position(0.0) - on_before).norm(), 1e-3) << "plan " << k;
  }
}

// Cut off from dg-paas (util::PeerWatch): the agents' plans arrive and no dg-paas is matched.
// While one is matched, dg-guidance waits however long its assignment takes; once none is, it
// exits with util::kExitUnheard after guidance.unheard_restart_s (5 s) to be started again.
TEST(GuidanceService, HearingTheAgentsButNoPaasFor5sExitsToBeStartedAgain) {
  test::private_domain(81);
  test::Child guidance("dg-guidance", {"--log-level", "warn"});
  ASSERT_TRUE(guidance.started());
  dds::Participant node(dds::NodeOptions("test-guidance", msg::SENDER_TEST));
  auto plans = node.writer(dds::topic::AgentTrajectory, 0);
  auto paas = node.writer(dds::topic::FormationAssignment);
  ASSERT_TRUE(paas->wait_for_readers(1, 20s));
  Eigen::MatrixXd hover = Eigen::MatrixXd::Zero(traj::kCoeffs, 3);
  hover.row(0) = Eigen::Vector3d(0, 0, 1.5).transpose();
  const auto publish_for = [&](std::chrono::milliseconds span) -> std::optional<int> {
    const auto end = std::chrono::steady_clock::now() + span;
    while (std::chrono::steady_clock::now() < end) {
      msg::AgentTrajectory m;
      msgs::to_msg(traj::Trajectory(node.clock().now_ns(), Eigen::VectorXd::Constant(1, 1.0), hover), 0, m);
      plans->write(m);
      if (const auto code = guidance.wait(200ms)) return code;
    }
    return std::nullopt;
  };
  EXPECT_EQ(publish_for(8s), std::nullopt) << "gave up on a dg-paas that is matched but has no assignment yet";
  paas.reset();
  const auto gone = std::chrono::steady_clock::now();
  EXPECT_EQ(publish_for(4s), std::nullopt) << "gave up on dg-paas sooner than guidance.unheard_restart_s";
  EXPECT_EQ(publish_for(10s), util::kExitUnheard);
  EXPECT_LT(std::chrono::steady_clock::now() - gone, 8s);
}
