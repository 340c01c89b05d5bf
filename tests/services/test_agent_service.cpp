// dg-agent as a separate process over DDS. A drone that left is gone, as in the in-process runner:
// its host plans for it no more (before, it went on publishing the drone's last plan, and the other
// drones flew around that ghost), and after a new JOIN it starts afresh from where it hovers now.
// A drone that joined and has published no plan yet is where it joined.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "Odometry.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "formation/paas.hpp"
#include "guidance/dvs.hpp"
#include "msgs/convert.hpp"
#include "support/child.hpp"
#include "support/eventually.hpp"

using namespace dg;
using namespace std::chrono_literals;

namespace {

// The plans dg-agent publishes, per drone.
struct Heard {
  std::mutex mutex;
  std::map<int, int> plans;                   // how many
  std::map<int, Eigen::Vector3d> last_start;  // where its latest plan starts
  std::map<int, traj::Trajectory> latest;
  void add(const msg::AgentTrajectory& m) {
    auto t = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(mutex);
    ++plans[m.agent()];
    last_start[m.agent()] = t.position(0.0);
    latest[m.agent()] = std::move(t);
  }
  int count(int id) {
    std::lock_guard<std::mutex> lock(mutex);
    return plans[id];
  }
};

msg::SwarmEvent event(std::uint64_t id, formation::SwarmEvent::Kind kind, std::vector<int> agents,
                      std::vector<Eigen::Vector3d> at = {}) {
  msg::SwarmEvent m;
  msgs::to_msg(formation::SwarmEvent{id, kind, std::move(agents), std::move(at)}, m);
  return m;
}

}  // namespace

TEST(AgentService, ADroneThatLeftIsPlannedNoMoreAndStartsAfreshWhenItRejoins) {
  test::private_domain(30);
  test::Child agent("dg-agent", {"--ids", "1-2", "--log-level", "warn"});
  ASSERT_TRUE(agent.started());
  dds::Participant node(dds::NodeOptions("test-agent", msg::SENDER_TEST));
  Heard heard;
  auto plans = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) { heard.add(m); });
  auto events = node.writer(dds::topic::SwarmEvent);
  // The vehicles hover; drone 2 reappears elsewhere after its LEAVE, as dg-sim does on a JOIN.
  std::mutex where_mutex;
  std::map<int, Eigen::Vector3d> where{{1, {0, 0, 1.5}}, {2, {0, 3, 1.5}}};
  std::atomic<bool> done{false};
  std::thread vehicles([&] {
    std::map<int, std::unique_ptr<dds::Writer<msg::Odometry>>> out;
    for (int id : {1, 2}) out[id] = node.writer(dds::topic::Odometry, id);
    while (!done) {
      for (auto& [id, w] : out) {
        msg::Odometry m;
        m.agent(id);
        {
          std::lock_guard<std::mutex> lock(where_mutex);
          m.position(msgs::to_vec3(where.at(id)));
        }
        w->write(m);
      }
      std::this_thread::sleep_for(20ms);
    }
  });
  const auto stop_vehicles = [&] {
    done = true;
    vehicles.join();
  };

  ASSERT_TRUE(test::eventually([&] { return heard.count(1) >= 3 && heard.count(2) >= 3; }, 20s))
      << "no plans from dg-agent";
  auto leave = event(1, formation::SwarmEvent::Kind::Leave, {2});
  ASSERT_TRUE(events->write(leave));
  std::this_thread::sleep_for(500ms);  // a plan of drone 2 may still have been on its way
  const int after_leave = heard.count(2), one = heard.count(1);
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(heard.count(2), after_leave) << "drone 2 left, but its host still plans for it";
  EXPECT_GE(heard.count(1) - one, 5) << "drone 1 must go on (5 Hz)";

  {
    std::lock_guard<std::mutex> lock(where_mutex);
    where[2] = {4, -2, 1.0};
  }
  std::this_thread::sleep_for(200ms);  // the vehicle reports from where it rejoins before the JOIN
  auto join = event(2, formation::SwarmEvent::Kind::Join, {2}, {{4, -2, 1.0}});
  ASSERT_TRUE(events->write(join));
  EXPECT_TRUE(test::eventually([&] { return heard.count(2) >= after_leave + 3; }, 10s)) << "drone 2 rejoined, no plans";
  {
    std::lock_guard<std::mutex> lock(heard.mutex);
    EXPECT_LT((heard.last_start[2] - Eigen::Vector3d(4, -2, 1.0)).norm(), 0.05)
        << "the rejoined drone's plan starts at " << heard.last_start[2].transpose() << ", not where it hovers";
  }
  stop_vehicles();
  EXPECT_TRUE(agent.stop());
}

// Drone 1's slot runs at 1 m/s through the point where drone 2 joined; drone 2's host has not
// published a plan (it started late, as one did in a heart20 run over 5g-busy, and drone 17 flew
// into drone 12 at rest). Drone 1 keeps 2 r_a from it (before, it flew straight through), and
// flies on once drone 2's first plan takes it out of the way.
TEST(AgentService, ADroneThatHasPublishedNoPlanYetIsAvoidedWhereItJoined) {
  test::private_domain(31);
  test::Child agent("dg-agent", {"--id", "1", "--log-level", "warn"});
  ASSERT_TRUE(agent.started());
  dds::Participant node(dds::NodeOptions("test-agent", msg::SENDER_TEST));
  Heard heard;
  auto plans = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) { heard.add(m); });
  auto events = node.writer(dds::topic::SwarmEvent);
  auto assignments = node.writer(dds::topic::FormationAssignment);
  auto dvs = node.writer(dds::topic::Dvs);
  auto odometry = node.writer(dds::topic::Odometry, 1);
  auto drone2 = node.writer(dds::topic::AgentTrajectory, 2);
  ASSERT_TRUE(dvs->wait_for_readers(1, 20s));

  const Eigen::Vector3d centre(0, 0, 1.5);
  auto a = formation::solve_paas(formation::builtin_shape("hexagon"), {1, 2},
                                 {centre, centre + Eigen::Vector3d(0, 2, 0)}, {centre, std::nullopt, 1.0});
  a.seq = 1;
  const auto slot = std::find_if(a.slots.begin(), a.slots.end(), [](const formation::Slot& s) { return s.agent == 1; });
  const Eigen::Vector3d start = guidance::Dvs{centre, a.r, 1.0}.slot(slot->offset, a.r0);
  const Eigen::Vector3d blocker = start + Eigen::Vector3d(2.5, 0, 0);
  msg::FormationAssignment am;
  msgs::to_msg(a, am);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(traj::kCoeffs, 5);  // the centroid along x at 1 m/s
  c.row(0) = guidance::Dvs{centre, a.r, 1.0}.to_vector().transpose();
  c(1, 0) = 1.0;
  const std::int64_t t0 = node.clock().now_ns() + 1'000'000'000;
  msg::DvsTrajectory dm;
  msgs::to_msg(traj::Trajectory(t0, Eigen::VectorXd::Constant(1, 30.0), c), a.seq, dm);
  msg::Odometry om;
  om.agent(1);
  om.position(msgs::to_vec3(start));
  auto join = event(1, formation::SwarmEvent::Kind::Join, {1, 2}, {start, blocker});
  ASSERT_TRUE(events->write(join));
  ASSERT_TRUE(assignments->write(am));

  // Where drone 1's latest plan has it now, until mission time `until` (s after t0).
  double closest = INFINITY, furthest_x = -INFINITY;
  const auto fly_until = [&](double until) {
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < end &&
           node.clock().now_ns() < t0 + static_cast<std::int64_t>(1e9 * until)) {
      odometry->write(om);  // only the first plan starts from it
      dvs->write(dm);       // a DVS not renewed within 1 s counts as lost
      std::this_thread::sleep_for(50ms);
      std::lock_guard<std::mutex> lock(heard.mutex);
      if (!heard.latest.count(1)) continue;
      const traj::Trajectory& plan = heard.latest.at(1);
      const Eigen::Vector3d p = plan.position(plan.local_time(node.clock().now_ns()));
      closest = std::min(closest, (p - blocker).norm());
      furthest_x = std::max(furthest_x, p.x());
    }
  };
  fly_until(4.0);  // the slot is 1.5 m past drone 2 by then
  EXPECT_GE(closest, 0.4) << "drone 1 flew into a drone that had published no plan";
  Eigen::MatrixXd aside = Eigen::MatrixXd::Zero(traj::kCoeffs, 3);
  aside.row(0) = (blocker + Eigen::Vector3d(0, 4, 0)).transpose();
  msg::AgentTrajectory m2;
  msgs::to_msg(traj::Trajectory(node.clock().now_ns(), Eigen::VectorXd::Constant(1, 1.0), aside), 2, m2);
  ASSERT_TRUE(drone2->write(m2));
  fly_until(8.0);
  EXPECT_GT(furthest_x, blocker.x() + 1.0) << "drone 1 did not fly on once drone 2 had a plan";
  EXPECT_TRUE(agent.stop());
}
