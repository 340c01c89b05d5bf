// dg-agent as a separate process over DDS: a drone that left is gone, as in the in-process runner.
// Its host plans for it no more (before, it went on publishing the drone's last plan, and the other
// drones flew around that ghost), and after a new JOIN it starts afresh from where it hovers now.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <thread>

#include "AgentTrajectory.h"
#include "Odometry.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "msgs/convert.hpp"
#include "support/child.hpp"
#include "support/eventually.hpp"

using namespace dg;
using namespace std::chrono_literals;

namespace {

struct Heard {
  std::mutex mutex;
  std::map<int, int> plans;                   // per drone
  std::map<int, Eigen::Vector3d> last_start;  // where its latest plan starts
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
  auto plans = node.reader<msg::AgentTrajectory>(dds::Topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    const auto t = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(heard.mutex);
    ++heard.plans[m.agent()];
    heard.last_start[m.agent()] = t.position(0.0);
  });
  auto events = node.writer<msg::SwarmEvent>(dds::Topic::SwarmEvent);
  // The vehicles hover; drone 2 reappears elsewhere after its LEAVE, as dg-sim does on a JOIN.
  std::mutex where_mutex;
  std::map<int, Eigen::Vector3d> where{{1, {0, 0, 1.5}}, {2, {0, 3, 1.5}}};
  std::atomic<bool> done{false};
  std::thread vehicles([&] {
    std::map<int, std::unique_ptr<dds::Writer<msg::Odometry>>> out;
    for (int id : {1, 2}) out[id] = node.writer<msg::Odometry>(dds::Topic::Odometry, id);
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
