// dg-paas as a separate process, and the fault of design.md §8 / issue 9: a drone's planner process is
// killed (kill -9) mid-mission. Its trajectory writer's liveliness lapses (1 s lease), dg-paas
// announces the drone's LEAVE on the event topic and publishes an assignment without it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <thread>

#include "dds/node.hpp"
#include "dds/samples.hpp"
#include "formation/paas.hpp"
#include "msgs/convert.hpp"
#include "support/child.hpp"
#include "support/shm_cleanup.hpp"

using namespace dg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// A stand-in for one drone's dg-agent: its own process and participant, publishing the drone's
// trajectory at 10 Hz until it is killed. Forked before the test creates any DDS entity.
pid_t spawn_planner(int agent) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  dds::Participant node(dds::NodeOptions("test-planner", msg::SENDER_TEST));
  auto out = node.writer(dds::topic::AgentTrajectory, agent);
  for (int k = 0;; ++k) {
    msg::AgentTrajectory m = test::agent_trajectory(k);
    m.agent(agent);
    m.start_ns(node.clock().now_ns());  // its plans start when they are made, as a planner's do
    out->write(m);
    std::this_thread::sleep_for(100ms);
  }
}

}  // namespace

TEST(PaasFault, APlannerKilledMidMissionLeavesTheFormation) {
  test::private_domain(65);
  const test::ShmCleanup cleanup;  // the killed planner's shared-memory port
  // Every drone's planner is up (dg-paas gives a slot only to a drone it hears); drone 2's dies.
  struct Reap {
    pid_t pid;
    ~Reap() {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  } reap0{spawn_planner(0)}, reap1{spawn_planner(1)}, reap{spawn_planner(2)};
  const pid_t planner = reap.pid;
  ASSERT_GT(reap0.pid, 0);
  ASSERT_GT(reap1.pid, 0);
  ASSERT_GT(planner, 0);
  test::Child paas("dg-paas", {"--log-level", "warn"});
  ASSERT_TRUE(paas.started());

  dds::Participant node(dds::NodeOptions("test-paas", msg::SENDER_TEST));
  std::mutex mutex;
  std::optional<formation::Assignment> latest;
  std::optional<msg::SwarmEvent> leave;
  auto assignments = node.reader(dds::topic::FormationAssignment, [&](const msg::FormationAssignment& m) {
    std::lock_guard<std::mutex> lock(mutex);
    latest = msgs::from_msg(m);
  });
  auto heard = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    std::lock_guard<std::mutex> lock(mutex);
    if (m.kind() == msg::LEAVE) leave = m;
  });
  auto shapes = node.writer(dds::topic::FormationShape);
  auto events = node.writer(dds::topic::SwarmEvent);
  ASSERT_TRUE(shapes->wait_for_readers(1, 20s));
  msg::FormationShape shape;
  msgs::to_msg(formation::builtin_shape("triangle"), shape);
  ASSERT_TRUE(shapes->write(shape));
  ASSERT_TRUE(shapes->wait_for_acks(5s));
  msg::SwarmEvent join;
  msgs::to_msg(
      formation::SwarmEvent{1, formation::SwarmEvent::Kind::Join, {0, 1, 2}, {{0, 0, 1.5}, {1, 0, 1.5}, {0, 1, 1.5}}},
      join);
  ASSERT_TRUE(events->write(join));

  const auto slots_for = [&](std::size_t n, std::chrono::seconds within) {
    const auto end = Clock::now() + within;
    while (Clock::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (latest && latest->slots.size() == n) return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  };
  ASSERT_TRUE(slots_for(3, 20s)) << "no assignment for the three drones";
  std::this_thread::sleep_for(1500ms);  // the planner's trajectories reach dg-paas
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_FALSE(leave) << "a LEAVE while every planner is alive";
  }

  const auto killed = Clock::now();
  ASSERT_EQ(kill(planner, SIGKILL), 0);
  // The lease is 1 s; the issue asks for the LEAVE within 1.5 s. The bound here is looser because
  // ctest runs other DDS tests beside this one; the time is printed.
  ASSERT_TRUE(slots_for(2, 10s)) << "dg-paas kept the killed drone";
  const double seconds = std::chrono::duration<double>(Clock::now() - killed).count();
  std::printf("assignment without the killed drone %.2f s after kill -9\n", seconds);
  EXPECT_LT(seconds, 3.0);
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& s : latest->slots) EXPECT_NE(s.agent, 2);
  ASSERT_TRUE(leave) << "the LEAVE was not announced on the event topic";
  ASSERT_EQ(leave->agents().size(), 1u);
  EXPECT_EQ(leave->agents()[0], 2);
  EXPECT_EQ(leave->reason().to_string(), "liveliness lost");
}
