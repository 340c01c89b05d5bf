// An operator's bad day between processes (label `faults`): dg-paas stopped for seconds (SIGSTOP, as
// a starved CPU or a swapping machine would), dg-guidance or a drone's simulator killed. No healthy
// drone is taken as gone, and the mission still succeeds with no collision, on the drones that
// remain.
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formation/paas.hpp"
#include "support/child.hpp"
#include "support/launch_run.hpp"
#include "support/shm_cleanup.hpp"

using namespace std::chrono_literals;
using dg::test::RunDir;
using dg::test::slurp;
using nlohmann::json;

namespace {

const std::string kDiamond = std::string(DG_SCENARIOS) + "/diamond4-gap1.7.yaml";

// diamond4 through the 1.7 m gap with these dg-launch arguments; the run must succeed. Returns the
// events dg-record heard, in order, after the start JOIN.
std::vector<json> mission_with(const RunDir& dir, const std::vector<std::string>& args, int salt) {
  dg::test::private_domain(salt);
  const dg::test::ShmCleanup cleanup;
  std::vector<std::string> argv = {kDiamond, "--out", dir.path.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  dg::test::Child launch("dg-launch", argv, dir.log());
  const auto [metrics, log] = dg::test::finished_mission(launch, dir, 90s);
  std::printf("%s: t_f %s s, min agent distance %s m\n", args.back().c_str(), metrics["t_f"].dump().c_str(),
              metrics["min_agent_distance"].dump().c_str());
  std::vector<json> events;
  std::istringstream lines(slurp(dir.path / "events.jsonl"));
  for (std::string line; std::getline(lines, line);) events.push_back(json::parse(line));
  EXPECT_FALSE(events.empty()) << log;
  if (!events.empty()) events.erase(events.begin());
  return events;
}

std::set<int> left(const std::vector<json>& events) {
  std::set<int> out;
  for (const json& e : events)
    if (e["kind"] == "leave")
      for (int id : e["agents"]) out.insert(id);
  return out;
}

}  // namespace

// Before, dg-paas judged silence on its own clock: after a 3 s stop it took all four drones as gone
// (LEAVE 4 -> 0) before it read the plans waiting in its queue.
TEST(LaunchFaults, DgPaasStopped3sTakesNoDroneForGone) {
  const RunDir dir("stall-paas");
  const auto events = mission_with(dir, {"--fault", "stall:dg-paas@3+3"}, 7);
  EXPECT_TRUE(events.empty()) << json(events).dump();
}

// dg-launch starts it again (--respawn's default); the new instance resumes from the formation the
// drones fly. Before, the swarm hovered until the time limit.
TEST(LaunchFaults, AKilledGuidanceIsStartedAgainAndTheMissionSucceeds) {
  const RunDir dir("kill-guidance");
  mission_with(dir, {"--fault", "kill:dg-guidance@3"}, 13);
  bool again = false;
  for (const json& p : json::parse(slurp(dir.path / "processes.json")))
    again = again || p["name"] == "dg-guidance-restart";
  EXPECT_TRUE(again) << slurp(dir.path / "processes.json");
}

// Its vehicle is gone: its host stops planning it, dg-paas takes it as gone, the others re-form.
// Before, its host planned on from the last odometry and the run ended at the time limit.
TEST(LaunchFaults, ADroneWhoseSimulatorIsKilledLeavesAndTheOthersSucceed) {
  const RunDir dir("kill-sim");
  const auto events = mission_with(dir, {"--fault", "kill:dg-sim-1@3"}, 17);
  EXPECT_EQ(left(events), std::set<int>{1}) << json(events).dump();
}
