// An operator's bad day between processes (label `faults`): dg-paas or a drone's host stopped for
// seconds (SIGSTOP, as a starved CPU or a swapping machine would), dg-guidance or a drone's
// simulator killed, absurd samples sent into a flying mission. No healthy drone is taken as gone,
// and the mission still succeeds with no collision, on the drones that remain.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "FormationAssignment.h"
#include "FormationShape.h"
#include "MissionGoal.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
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

std::set<int> with_kind(const std::vector<json>& events, const std::string& kind) {
  std::set<int> out;
  for (const json& e : events)
    if (e["kind"] == kind)
      for (int id : e["agents"]) out.insert(id);
  return out;
}
std::set<int> left(const std::vector<json>& events) { return with_kind(events, "leave"); }

dg::msg::Vec3 vec3(double x, double y, double z) {
  dg::msg::Vec3 v;
  v.x(x), v.y(y), v.z(z);
  return v;
}
dg::msg::Ring circle(double cx, double cy, double r, int n, double turn) {
  dg::msg::Ring ring;
  for (int i = 0; i < n; ++i) {
    dg::msg::Vec2 p;
    p.x(cx + r * std::cos(turn * 2 * M_PI * i / n));
    p.y(cy + r * std::sin(turn * 2 * M_PI * i / n));
    ring.points().push_back(p);
  }
  return ring;
}
// The probe at the limits: 32 layers, each a 1024-gon with 16 holes of 1024 (about 9 MB).
dg::msg::FormationShape tower() {
  dg::msg::FormationShape m;
  m.name("tower");
  for (int z = 0; z < 32; ++z) {
    dg::msg::ShapeLayer layer;
    layer.z(z);
    layer.outer(circle(0, 0, 10, 1024, 1));
    for (int h = 0; h < 16; ++h)
      layer.holes().push_back(circle(6 * std::cos(h * M_PI / 8), 6 * std::sin(h * M_PI / 8), 0.8, 1024, -1));
    m.layers().push_back(std::move(layer));
  }
  return m;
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

// A drone whose host stops 3 s is taken as gone while its planner is silent and joins again when it
// plans; no other drone leaves, and the swarm re-forms.
TEST(LaunchFaults, ADroneHostStopped3sLeavesJoinsAgainAndTheMissionSucceeds) {
  const RunDir dir("stall-agent");
  const auto events = mission_with(dir, {"--fault", "stall:dg-agent-1@3+3"}, 19);
  EXPECT_TRUE(left(events) == std::set<int>{} || left(events) == std::set<int>{1}) << json(events).dump();
  EXPECT_EQ(left(events), with_kind(events, "join")) << json(events).dump();
}

// Sent into a flying mission by a plain participant: a JOIN at 1e300 and a goal at 1e300 (every
// reader drops them), a LEAVE of drones that never were (PAAS changes nothing), JOINs of 500 drones
// that do not exist (no slot for them, as none is heard; they leave after paas.unheard_s), and the
// 9 MB 32-layer shape, valid but not formable by four drones (dg-paas validates it off its loop and
// refuses it). Before, the shape kept dg-paas busy 24 s and it took all four drones as gone; the
// JOIN failed every later assignment; the LEAVE kept the run from ever being done; the formation
// scaled for 504 sent the four out of the mission box.
TEST(LaunchFaults, AbsurdSamplesSentIntoAFlyingMissionAreRefusedAndItSucceeds) {
  const RunDir dir("absurd");
  dg::test::private_domain(23);
  const dg::test::ShmCleanup cleanup;
  dg::test::Child launch("dg-launch", {kDiamond, "--out", dir.path.string()}, dir.log());
  {
    dg::dds::Participant node(dg::dds::NodeOptions("test-attacker", dg::msg::SENDER_TEST));
    std::atomic<int> assignments{0};
    auto heard =
        node.reader(dg::dds::topic::FormationAssignment, [&](const dg::msg::FormationAssignment&) { ++assignments; });
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (assignments == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(50ms);
    ASSERT_GT(assignments, 0) << slurp(dir.log());
    std::this_thread::sleep_for(1s);  // flying

    auto events = node.writer(dg::dds::topic::SwarmEvent);
    auto goals = node.writer(dg::dds::topic::MissionGoal);
    auto shapes = node.writer(dg::dds::topic::FormationShape);
    ASSERT_TRUE(events->wait_for_readers(2, 5000ms) && goals->wait_for_readers(1, 5000ms) &&
                shapes->wait_for_readers(1, 5000ms));
    dg::msg::SwarmEvent far;
    far.event_id(7001), far.kind(dg::msg::JOIN), far.agents({7}), far.positions({vec3(1e300, 0, 1.5)});
    events->write(far);
    dg::msg::SwarmEvent never;
    never.event_id(7002), never.kind(dg::msg::LEAVE), never.agents({900, 901});
    events->write(never);
    dg::msg::MissionGoal goal;
    goal.position(vec3(0, 1e300, 1.5)), goal.v_max(1.0), goal.a_max(2.0);
    goals->write(goal);
    for (int k = 0; k < 2; ++k) {  // 500 drones that do not exist, 250 per JOIN
      dg::msg::SwarmEvent phantoms;
      phantoms.event_id(7100 + k), phantoms.kind(dg::msg::JOIN);
      for (int i = 0; i < 250; ++i) {
        phantoms.agents().push_back(100 + 250 * k + i);
        phantoms.positions().push_back(vec3(-15 + 0.5 * (i % 50), 6 + 0.5 * (i / 50) + 3 * k, 1.5));
      }
      events->write(phantoms);
    }
    dg::msg::FormationShape shape = tower();
    shapes->write(shape);
    EXPECT_TRUE(events->wait_for_acks(5000ms) && shapes->wait_for_acks(10000ms));
  }
  const auto [metrics, log] = dg::test::finished_mission(launch, dir, 90s);
  std::vector<json> events;
  std::istringstream lines(slurp(dir.path / "events.jsonl"));
  for (std::string line; std::getline(lines, line);) events.push_back(json::parse(line));
  std::set<int> never{900, 901};
  for (int id = 100; id < 600; ++id) never.insert(id);
  EXPECT_EQ(left(events), never) << json(events).dump();  // no drone of the mission
  ASSERT_EQ(metrics["refused_events"].size(), 1u) << metrics.dump();
  EXPECT_EQ(metrics["refused_events"][0]["reason"], "unknown: [900, 901]");
  EXPECT_EQ(metrics["dropped_samples"]["events"]["beyond a limit"], 1) << metrics.dump();
  const std::string paas = slurp(dir.path / "logs" / "dg-paas.log");
  EXPECT_NE(paas.find("shape 'tower' refused"), std::string::npos) << paas;
}
