// The whole system as separate processes over DDS, on a shipped scenario: dg-sim, dg-mapper,
// dg-paas, dg-guidance, dg-agent and `dg-ctl start`. Four drones 3.5 m wide fly through a 1.7 m gap
// to the goal. What they flew (the latest plan at every instant, sampled at 100 Hz) must have no
// collision with the ground-truth wall or with each other (DESIGN §8). dg-record, listening beside
// them, must write the run folder with the same verdict from the odometry it heard.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "AgentTrajectory.h"
#include "dds/node.hpp"
#include "metrics/metrics.hpp"
#include "msgs/convert.hpp"
#include <nlohmann/json.hpp>
#include "scenario/scenario.hpp"
#include "support/child.hpp"

using namespace dg;
using namespace std::chrono_literals;

TEST(Mission, Diamond4ThroughTheGap17MultiProcess) {
  const std::string file = std::string(DG_SCENARIOS) + "/diamond4-gap1.7.yaml";
  const auto sc = scenario::load_scenario(file);
  test::private_domain(100);
  dds::Participant node(dds::NodeOptions("test-mission", msg::SENDER_TEST));
  std::mutex mutex;
  std::map<int, std::vector<traj::Trajectory>> flown;  // agent -> every plan, in arrival order
  auto plans = node.reader<msg::AgentTrajectory>(dds::Topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    std::lock_guard<std::mutex> lock(mutex);
    flown[m.agent()].push_back(msgs::from_msg(m));
  });
  const std::string log = "warn";
  const auto run_dir = std::filesystem::temp_directory_path() / ("dg-mission-" + std::to_string(getpid()));
  test::Child record("dg-record", {"--out", run_dir.string(), "--scenario", file, "--log-level", log});
  test::Child sim("dg-sim", {file, "--odom-rate", "100", "--log-level", log});
  test::Child mapper("dg-mapper", {"--scenario", file, "--log-level", log});
  test::Child paas("dg-paas", {"--log-level", log});
  test::Child guidance("dg-guidance", {"--log-level", log});
  test::Child agents("dg-agent", {"--ids", "0-3", "--log-level", log});
  test::Child ctl("dg-ctl", {"--log-level", log, "start", file});

  // Until every drone's latest plan ends at rest near the goal, or the scenario's time limit.
  const auto at_goal = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    if (flown.size() < 4) return false;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& [id, list] : flown) {
      const auto& t = list.back();
      if (t.velocity(t.duration()).norm() > 0.05) return false;
      centroid += t.position(t.duration()) / 4.0;
    }
    return (centroid - sc.goal).norm() < 0.5;
  };
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(sc.time_limit);
  while (!at_goal() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(100ms);
  std::this_thread::sleep_for(3s);  // the drones fly out the plans that end at the goal
  for (test::Child* c : {&ctl, &agents, &guidance, &paas, &mapper, &sim, &record}) EXPECT_TRUE(c->stop());
  ASSERT_TRUE(at_goal()) << "the formation did not reach the goal within " << sc.time_limit << " s";

  std::ifstream metrics_file(run_dir / "metrics.json");
  ASSERT_TRUE(metrics_file) << "dg-record wrote no metrics.json";
  const auto recorded = nlohmann::json::parse(metrics_file);
  EXPECT_TRUE(recorded["success"].get<bool>()) << recorded.dump();
  std::printf("dg-record: success %d, t_f %s s, min obstacle clearance %s m, min agent distance %s m\n",
              recorded["success"].get<bool>(), recorded["t_f"].dump().c_str(),
              recorded["min_obstacle_clearance"].dump().c_str(), recorded["min_agent_distance"].dump().c_str());
  EXPECT_EQ(recorded["collisions"]["obstacle"], 0);
  EXPECT_EQ(recorded["collisions"]["agent"], 0);
  EXPECT_GT(std::filesystem::file_size(run_dir / "states.csv"), 1000u);
  EXPECT_GT(std::filesystem::file_size(run_dir / "dvs.csv"), 1000u);
  // The swarm map as dg-record heard and decoded it: the gap wall is in the last one.
  std::ifstream maps(run_dir / "map.jsonl");
  std::string line, last_map;
  while (std::getline(maps, line)) last_map = line;
  EXPECT_FALSE(last_map.empty()) << "dg-record wrote no map";
  if (!last_map.empty()) {
    EXPECT_GT(nlohmann::json::parse(last_map)["points"].size(), 100u);
  }
  std::filesystem::remove_all(run_dir);

  // What each drone flew: at time t, its latest plan that had started by t.
  std::lock_guard<std::mutex> lock(mutex);
  std::int64_t t_begin = INT64_MAX, t_end = 0;
  for (const auto& [id, list] : flown) {
    t_begin = std::min(t_begin, list.front().t0_ns());
    t_end = std::max(t_end, list.back().t0_ns());
  }
  metrics::MetricsRecorder recorder(sc.world, sc.agents.radius);
  for (std::int64_t t = t_begin; t <= t_end; t += 10'000'000) {
    std::map<int, Eigen::Vector3d> positions;
    for (const auto& [id, list] : flown) {
      const traj::Trajectory* current = nullptr;
      for (const auto& plan : list)
        if (plan.t0_ns() <= t) current = &plan;
      if (current) positions[id] = current->position(current->local_time(t));
    }
    recorder.add_sample(1e-9 * static_cast<double>(t - t_begin), positions);
  }
  EXPECT_EQ(recorder.collisions().obstacle, 0);
  EXPECT_EQ(recorder.collisions().agent, 0);
  EXPECT_GE(recorder.min_obstacle_clearance(), sc.agents.radius);
  EXPECT_GE(recorder.min_agent_distance(), 2 * sc.agents.radius);
  std::printf("flown %.1f s: min obstacle clearance %.3f m, min agent distance %.3f m\n", 1e-9 * (t_end - t_begin),
              recorder.min_obstacle_clearance(), recorder.min_agent_distance());
}
