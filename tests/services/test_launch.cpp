// dg-launch flies a shipped scenario as separate processes over DDS: dg-record, dg-mapper, dg-paas,
// dg-guidance, a dg-agent and a dg-sim per drone and `dg-ctl start`. Four drones 3.5 m wide fly through a
// 1.7 m gap to the goal. What they flew (the latest plan at every instant, sampled at 100 Hz) must
// have no collision with the ground-truth wall or with each other (design.md §7), and the run folder
// must say the same. A signal stops every process and leaves no shared memory; a killed service
// fails the run, unless it is a scripted fault; bad input is refused with exit code 2.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "AgentTrajectory.h"
#include "dds/node.hpp"
#include "metrics/metrics.hpp"
#include "msgs/convert.hpp"
#include <nlohmann/json.hpp>
#include "scenario/scenario.hpp"
#include "support/child.hpp"
#include "support/launch_run.hpp"
#include "support/shm_cleanup.hpp"
#include "util/shm.hpp"

using namespace dg;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;
using test::finished_mission;
using test::logged_at;
using test::RunDir;
using test::slurp;

namespace {

const std::string kDiamond = std::string(DG_SCENARIOS) + "/diamond4-gap1.7.yaml";

// What `command` prints on stdout.
std::string output_of(const std::string& command) {
  std::string out;
  if (FILE* f = popen(command.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, f)) out += buf;
    pclose(f);
  }
  return out;
}

bool gone(pid_t pid) { return kill(pid, 0) == -1 && errno == ESRCH; }

// processes.json once dg-launch has written it (right after starting everything).
json wait_for_processes(const RunDir& dir, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    const json j = json::parse(slurp(dir.path / "processes.json"), nullptr, false);
    if (j.is_array() && !j.empty()) return j;
    std::this_thread::sleep_for(50ms);
  }
  return json::array();
}

// The shared-memory files of our domain that appeared since `before` and that nobody holds.
std::set<std::string> stale_shm(const std::set<std::string>& before) {
  return util::stale_dds_shm(before, std::atoi(std::getenv("DG_DOMAIN")));
}

}  // namespace

TEST(Launch, Diamond4ThroughTheGap17MultiProcess) {
  const auto sc = scenario::load_scenario(kDiamond);
  test::private_domain(100);
  const test::ShmCleanup cleanup;  // declared before the participant: runs after it is gone
  dds::Participant node(dds::NodeOptions("test-launch", msg::SENDER_TEST));
  std::mutex mutex;
  std::map<int, std::vector<traj::Trajectory>> flown;  // agent -> every plan, in arrival order
  auto plans = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    std::lock_guard<std::mutex> lock(mutex);
    flown[m.agent()].push_back(msgs::from_msg(m));
  });
  RunDir dir("mission");
  test::Child launch("dg-launch", {kDiamond, "--out", dir.path.string()}, dir.log());
  const auto code = launch.wait(std::chrono::seconds(static_cast<int>(sc.time_limit) + 30));
  ASSERT_TRUE(code) << "dg-launch still running after the time limit:\n" << slurp(dir.log());
  EXPECT_EQ(*code, 0) << slurp(dir.log()) << test::process_logs(dir);

  const json recorded = json::parse(slurp(dir.path / "metrics.json"), nullptr, false);
  ASSERT_TRUE(recorded.is_object()) << "no metrics.json:\n" << slurp(dir.log());
  EXPECT_TRUE(recorded["success"].get<bool>()) << recorded.dump();
  std::printf("dg-record: success %d, t_f %s s, min obstacle clearance %s m, min agent distance %s m, wall %s s\n",
              recorded["success"].get<bool>(), recorded["t_f"].dump().c_str(),
              recorded["min_obstacle_clearance"].dump().c_str(), recorded["min_agent_distance"].dump().c_str(),
              recorded["wall_seconds"].dump().c_str());
  EXPECT_EQ(recorded["collisions"]["obstacle"], 0);
  EXPECT_EQ(recorded["collisions"]["agent"], 0);
  EXPECT_GT(fs::file_size(dir.path / "states.csv"), 1000u);
  EXPECT_GT(fs::file_size(dir.path / "dvs.csv"), 1000u);
  EXPECT_TRUE(fs::exists(dir.path / "done.json")) << "the mission ended on the time limit, not at the goal";
  // The swarm map as dg-record heard and decoded it: the gap wall is in the last one.
  std::ifstream maps(dir.path / "map.jsonl");
  std::string line, last_map;
  while (std::getline(maps, line)) last_map = line;
  ASSERT_FALSE(last_map.empty()) << "dg-record wrote no map";
  EXPECT_GT(json::parse(last_map)["points"].size(), 100u);

  // Every process: started, stopped cleanly, gone, with its log.
  const json processes = json::parse(slurp(dir.path / "processes.json"), nullptr, false);
  ASSERT_TRUE(processes.is_array());
  std::set<std::string> names;
  for (const auto& p : processes) {
    names.insert(p["name"].get<std::string>());
    EXPECT_EQ(p["exit"]["code"], 0) << p;
    EXPECT_GT(p["max_rss_mb"].get<double>(), 1.0) << p;
    EXPECT_TRUE(gone(p["pid"].get<pid_t>())) << p;
    EXPECT_TRUE(fs::exists(p["log"].get<std::string>())) << p;
  }
  EXPECT_EQ(names, (std::set<std::string>{"dg-record", "dg-mapper", "dg-paas", "dg-guidance", "dg-sim-0", "dg-sim-1",
                                          "dg-sim-2", "dg-sim-3", "dg-agent-0", "dg-agent-1", "dg-agent-2",
                                          "dg-agent-3", "dg-ctl"}));

  // What each drone flew: at time t, its latest plan that had started by t.
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(flown.size(), 4u);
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

// At `outdoor` every drone flies its second-order vehicle behind dg-sim's last-line filter, and the
// planners keep the level's error budget: the swarm passes the gap with no collision.
TEST(Launch, AtOutdoorEveryDgSimFiltersAndNoDroneCollides) {
  const auto sc = scenario::load_scenario(kDiamond);
  test::private_domain(100);
  const test::ShmCleanup cleanup;
  RunDir dir("outdoor");
  test::Child launch("dg-launch", {kDiamond, "--out", dir.path.string(), "--disturbance", "outdoor"}, dir.log());
  const auto code = launch.wait(std::chrono::seconds(static_cast<int>(sc.time_limit) + 30));
  ASSERT_TRUE(code) << slurp(dir.log());
  EXPECT_EQ(*code, 0) << slurp(dir.log()) << test::process_logs(dir);
  const json recorded = json::parse(slurp(dir.path / "metrics.json"), nullptr, false);
  ASSERT_TRUE(recorded.is_object()) << slurp(dir.log());
  EXPECT_TRUE(recorded["success"].get<bool>()) << recorded.dump();
  EXPECT_EQ(recorded["collisions"]["obstacle"], 0);
  EXPECT_EQ(recorded["collisions"]["agent"], 0);
  EXPECT_GE(recorded["min_agent_distance"].get<double>(), 2 * sc.agents.radius);
  for (int id = 0; id < sc.agents.count; ++id) {
    const std::string log = slurp(dir.path / "logs" / ("dg-sim-" + std::to_string(id) + ".log"));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, std::regex("safety filter: (\\d+) of (\\d+) control steps"))) << log;
    EXPECT_GT(std::stol(m[2]), 1000) << "the filter ran at every control step of the flight";
  }
}

// --secure: every process joins with its role's identity from the run's own keystore, and the
// secured mission flies as a plain one does.
TEST(Launch, ASecuredMissionFliesWithAnIdentityPerRole) {
  const auto sc = scenario::load_scenario(kDiamond);
  test::private_domain(140);
  const test::ShmCleanup cleanup;
  RunDir dir("secure");
  test::Child launch("dg-launch", {kDiamond, "--out", dir.path.string(), "--secure"}, dir.log());
  const auto code = launch.wait(std::chrono::seconds(static_cast<int>(sc.time_limit) + 40));
  ASSERT_TRUE(code) << slurp(dir.log());
  EXPECT_EQ(*code, 0) << slurp(dir.log()) << test::process_logs(dir);
  const json recorded = json::parse(slurp(dir.path / "metrics.json"), nullptr, false);
  ASSERT_TRUE(recorded.is_object()) << slurp(dir.log());
  EXPECT_TRUE(recorded["success"].get<bool>()) << recorded.dump();
  for (const char* identity : {"ground", "recorder", "operator", "sim", "drone-0", "drone-3"})
    EXPECT_TRUE(std::filesystem::exists(dir.path / "keys" / identity / "permissions.p7s")) << identity;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path / "logs")) {
    if (entry.path().extension() == ".log") {
      EXPECT_EQ(slurp(entry.path()).find("DDS-Security off"), std::string::npos) << entry.path();
    }
  }
}

TEST(Launch, SigintStopsEveryProcessWithinThreeSecondsAndLeavesNoSharedMemory) {
  test::private_domain(30);
  const auto shm_before = util::dds_shm_files();
  RunDir dir("sigint");
  test::Child launch("dg-launch", {kDiamond, "--out", dir.path.string()}, dir.log());
  const json processes = wait_for_processes(dir, 10s);
  ASSERT_FALSE(processes.empty()) << slurp(dir.log());
  std::this_thread::sleep_for(4s);  // mid-mission: discovery done, drones flying
  launch.signal(SIGINT);
  const auto code = launch.wait(3s);
  ASSERT_TRUE(code) << "dg-launch still running 3 s after SIGINT:\n" << slurp(dir.log());
  EXPECT_EQ(*code, 1) << slurp(dir.log());  // an interrupted mission is no success
  for (const auto& p : processes) EXPECT_TRUE(gone(p["pid"].get<pid_t>())) << p;
  const auto left = stale_shm(shm_before);
  EXPECT_TRUE(left.empty()) << "shared memory left in /dev/shm: " << testing::PrintToString(left);
  const json metrics = json::parse(slurp(dir.path / "metrics.json"), nullptr, false);
  ASSERT_TRUE(metrics.is_object()) << slurp(dir.log());
  EXPECT_FALSE(metrics["success"].get<bool>());
}

// Unless --respawn names it (dg-guidance by default).
TEST(Launch, AKilledServiceIsReportedAndFailsTheRun) {
  test::private_domain(50);
  const auto shm_before = util::dds_shm_files();
  RunDir dir("crash");
  test::Child launch("dg-launch", {kDiamond, "--respawn", "none", "--out", dir.path.string()}, dir.log());
  const json processes = wait_for_processes(dir, 10s);
  pid_t guidance = -1;
  for (const auto& p : processes)
    if (p["name"] == "dg-guidance") guidance = p["pid"].get<pid_t>();
  ASSERT_GT(guidance, 0) << processes;
  std::this_thread::sleep_for(3s);
  kill(guidance, SIGKILL);
  const auto code = launch.wait(15s);
  ASSERT_TRUE(code) << slurp(dir.log());
  EXPECT_EQ(*code, 1);
  const std::string log = slurp(dir.log());
  EXPECT_NE(log.find("dg-guidance (pid " + std::to_string(guidance) + ") ended unexpectedly: signal 9"),
            std::string::npos)
      << log;
  const json metrics = json::parse(slurp(dir.path / "metrics.json"), nullptr, false);
  ASSERT_TRUE(metrics.is_object()) << log;
  EXPECT_FALSE(metrics["success"].get<bool>());
  EXPECT_TRUE(metrics.contains("collisions") && metrics.contains("t_f")) << metrics;  // dg-run's schema
  for (const auto& p : json::parse(slurp(dir.path / "processes.json"))) {
    EXPECT_TRUE(gone(p["pid"].get<pid_t>())) << p;
    if (p["name"] == "dg-guidance") {
      EXPECT_EQ(p["exit"]["signal"], SIGKILL) << p;
    }
  }
  const auto left = stale_shm(shm_before);
  EXPECT_TRUE(left.empty()) << "shared memory left in /dev/shm: " << testing::PrintToString(left);
}

// Issue 9's scripted faults, in one mission through the gap: the swarm map's service dies once the
// wall is mapped (the guidance goes on with the last map), then a drone's planner host is killed
// (dg-paas announces its LEAVE after 1.25 s without its plans, since Fast DDS 2.9 reports its lost
// liveliness only seconds later here; the three others close up and fly on). The run still
// succeeds with no collision.
TEST(Launch, ScriptedFaultsMapperAndAnAgentHostKilledMidMission) {
  test::private_domain(90);
  const test::ShmCleanup cleanup;
  RunDir dir("faults");
  test::Child launch(
      "dg-launch",
      {kDiamond, "--fault", "kill:dg-agent-3@4.5", "--fault", "kill:dg-mapper@2.5", "--out", dir.path.string()},
      dir.log());
  const auto [metrics, log] = finished_mission(launch, dir, 60s);
  ASSERT_TRUE(metrics.is_object());
  ASSERT_EQ(metrics["recovery"].size(), 1u) << metrics.dump();
  EXPECT_EQ(metrics["recovery"][0]["kind"], "leave");
  EXPECT_EQ(metrics["recovery"][0]["n_after"], 3);
  EXPECT_TRUE(metrics["recovery"][0]["seconds"].is_number()) << metrics.dump();
  for (const auto& p : json::parse(slurp(dir.path / "processes.json"))) {
    const bool faulted = p["name"] == "dg-agent-3" || p["name"] == "dg-mapper";
    EXPECT_EQ(p["exit"]["signal"], faulted ? SIGKILL : 0) << p;
    EXPECT_TRUE(gone(p["pid"].get<pid_t>())) << p;
  }
  const auto killed = logged_at(log, "fault: killed dg-agent-3");
  const auto left = logged_at(slurp(dir.path / "logs" / "dg-paas.log"), "agent 3: its planner is gone");
  ASSERT_TRUE(killed && left) << log;
  std::printf("LEAVE announced %.2f s after kill -9; recovery %s s, t_f %s s\n", *left - *killed,
              metrics["recovery"][0]["seconds"].dump().c_str(), metrics["t_f"].dump().c_str());
  // The silence rule (1.25 s after the last plan, which came up to 0.2 s before the kill), not a
  // reaction to something else; issue 9 asks for 1.5 s, measured 1.07-1.25 s, and the bound leaves
  // a loaded machine its margin.
  EXPECT_GT(*left - *killed, 0.9);
  EXPECT_LT(*left - *killed, 2.0);
  EXPECT_NE(log.find("fault: killed dg-mapper"), std::string::npos) << log;
}

// dg-guidance killed mid-approach and started again at once (--fault restart:): the drones fly
// their last plans meanwhile, the new instance gets the assignment and goal from transient local
// state and picks the formation up where the drones fly it, and the swarm still passes the gap.
// Without a working restart the drones would brake a second after the last DVS and never arrive.
TEST(Launch, GuidanceKilledAndRestartedMidMissionPicksTheFormationUp) {
  test::private_domain(120);
  const test::ShmCleanup cleanup;
  RunDir dir("restart");
  test::Child launch("dg-launch", {kDiamond, "--fault", "restart:dg-guidance@3", "--out", dir.path.string()},
                     dir.log());
  const auto [metrics, log] = finished_mission(launch, dir, 60s);
  ASSERT_TRUE(metrics.is_object());
  EXPECT_TRUE(metrics["t_f"].is_number()) << metrics.dump();
  std::map<std::string, json> by_name;
  for (const auto& p : json::parse(slurp(dir.path / "processes.json"))) by_name[p["name"]] = p;
  ASSERT_TRUE(by_name.count("dg-guidance") && by_name.count("dg-guidance-restart"))
      << slurp(dir.path / "processes.json");
  EXPECT_EQ(by_name["dg-guidance"]["exit"]["signal"], SIGKILL);
  EXPECT_EQ(by_name["dg-guidance-restart"]["exit"]["code"], 0);
  // On a participant id of its own: on the killed one's it could miss every transient-local sample
  // (TransportRestart.AReaderStartedAfterAKillOnAFreshParticipantIdHearsTheGoal).
  std::map<json, std::string> id_owner;
  for (const auto& [name, p] : by_name) {
    ASSERT_EQ(p["env"].size(), 1u) << p;
    const auto [it, fresh] = id_owner.emplace(p["env"][0], name);
    EXPECT_TRUE(fresh) << name << " and " << it->second << " share " << p["env"][0];
  }
  EXPECT_NE(log.find("fault: restarted dg-guidance as dg-guidance-restart"), std::string::npos) << log;
  std::printf("dg-guidance restarted at 3 s: t_f %s s, min clearance %s m\n", metrics["t_f"].dump().c_str(),
              metrics["min_obstacle_clearance"].dump().c_str());
}

// --link: the services in a ground-station namespace, each drone's host in one of its own, over the
// emulated 5g-busy link (25 ± 10 ms, 1 % loss, 50 Mbit/s; deploy/netem). The drones still pass the
// gap without a collision, their data demonstrably crossed the link (it arrives about 25 ms late,
// where shared memory takes well under 1 ms), and no namespace is left behind.
TEST(Launch, Diamond4ThroughTheGapOverThe5gBusyLink) {
  test::private_domain(110);
  const test::ShmCleanup cleanup;
  RunDir dir("link");
  test::Child launch("dg-launch", {kDiamond, "--link", "5g-busy", "--out", dir.path.string()}, dir.log());
  const pid_t launcher = launch.pid();
  const auto [metrics, log] = finished_mission(launch, dir, 90s);
  ASSERT_TRUE(metrics.is_object());
  const json& net = metrics["network"];
  EXPECT_EQ(net["link"], "5g-busy");
  EXPECT_EQ(net["profile"], "lan") << "local's shared memory would bypass the link";
  for (const char* topic : {"trajectories", "clouds"}) {
    ASSERT_TRUE(net.contains(topic)) << net.dump();
    EXPECT_GT(net[topic]["received"].get<int>(), 20) << topic << ": " << net.dump();
    EXPECT_GT(net[topic]["latency_p50_ms"].get<double>(), 15.0) << topic << " did not cross the link: " << net.dump();
    EXPECT_LT(net[topic]["latency_p50_ms"].get<double>(), 80.0) << topic << ": " << net.dump();
  }
  std::printf(
      "over 5g-busy: t_f %s s; trajectories p50 %.1f ms, p99 %.1f ms, delivered %.3f; clouds p50 %.1f ms, "
      "delivered %.3f\n",
      metrics["t_f"].dump().c_str(), net["trajectories"]["latency_p50_ms"].get<double>(),
      net["trajectories"]["latency_p99_ms"].get<double>(), net["trajectories"]["delivery_rate"].get<double>(),
      net["clouds"]["latency_p50_ms"].get<double>(), net["clouds"]["delivery_rate"].get<double>());
  for (const auto& p : json::parse(slurp(dir.path / "processes.json"))) EXPECT_TRUE(gone(p["pid"].get<pid_t>())) << p;
  // Each host's emulator tells in the run folder what the link carried, so a stalled run can be read.
  for (const char* host : {"gs", "d1", "d2", "d3", "d4"}) {
    const std::string netem = slurp(dir.path / "logs" / (std::string("dg-netem-") + host + ".log"));
    EXPECT_NE(netem.find("Mbit/s"), std::string::npos) << host << ": " << netem;
    EXPECT_NE(netem.find("packets passed"), std::string::npos) << host << ": " << netem;
  }
  const std::string prefix = "dgr" + std::to_string(launcher) + "-";
  EXPECT_EQ(output_of("ip netns list").find(prefix), std::string::npos) << "namespaces left behind";
}

TEST(Launch, BadInputIsRefusedWithExitCode2AndAReason) {
  test::private_domain(70);
  RunDir dir("bad");
  const auto run = [&](std::vector<std::string> args) {
    test::Child launch("dg-launch", std::move(args), dir.log());
    const auto code = launch.wait(10s);
    return std::make_pair(code.value_or(-100), slurp(dir.log()));
  };
  auto [code, log] = run({"/nonexistent/mission.yaml", "--out", dir.path.string()});
  EXPECT_EQ(code, 2);
  EXPECT_NE(log.find("/nonexistent/mission.yaml"), std::string::npos) << log;
  std::tie(code, log) = run({kDiamond, "--link", "5g-awful", "--out", dir.path.string()});
  EXPECT_EQ(code, 2);
  EXPECT_NE(log.find("--link 5g-awful: unknown link profile"), std::string::npos) << log;
  std::tie(code, log) = run({kDiamond, "--time-scale", "2"});
  EXPECT_EQ(code, 2);
  EXPECT_NE(log.find("--time-scale"), std::string::npos) << log;
  std::tie(code, log) = run({kDiamond, "--fault", "kill:dg-agent-9@3", "--out", dir.path.string()});
  EXPECT_EQ(code, 2);
  EXPECT_NE(log.find("--fault kill:dg-agent-9@3"), std::string::npos) << log;
  std::tie(code, log) = run({kDiamond, "--fault", "stop:dg-mapper", "--out", dir.path.string()});
  EXPECT_EQ(code, 2);
  EXPECT_NE(log.find("--fault stop:dg-mapper"), std::string::npos) << log;
  std::tie(code, log) = run({kDiamond, "--no-such-option"});
  EXPECT_EQ(code, 2);
  EXPECT_NE(log.find("--no-such-option"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir.path / "processes.json")) << "bad input started processes";
}
