// dg-launch's process plan, without starting anything: which processes a scenario gets, in which
// order, with which command lines and environment, and which faults it accepts.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "launch/plan.hpp"
#include "scenario/scenario.hpp"

using namespace dg;
using launch::Plan;
using launch::PlanOptions;
using launch::ProcessSpec;
using Args = std::vector<std::string>;

namespace {

const std::string kDiamond = std::string(DG_SCENARIOS) + "/diamond4-gap1.7.yaml";

PlanOptions options(const std::string& file) {
  PlanOptions o;
  o.scenario_file = file;
  o.bin_dir = "/opt/dg/bin";
  o.out = "/tmp/run";
  o.domain = 42;
  o.log_level = "warn";
  return o;
}

std::vector<std::string> names(const Plan& plan) {
  std::vector<std::string> out;
  for (const auto& p : plan.processes) out.push_back(p.name);
  return out;
}

const ProcessSpec& process(const Plan& plan, const std::string& name) {
  const auto it =
      std::find_if(plan.processes.begin(), plan.processes.end(), [&](const ProcessSpec& p) { return p.name == name; });
  if (it == plan.processes.end()) throw std::runtime_error("no process " + name);
  return *it;
}

// The arguments after `--log-level LEVEL`, which every dg- process gets first, and after `--params
// FILE`, which every process that flies a part of the mission gets next.
Args args_of(const ProcessSpec& p) {
  const bool params = p.argv.size() > 4 && p.argv[3] == "--params";
  return Args(p.argv.begin() + (params ? 5 : 3), p.argv.end());
}

// A scenario of `count` drones and joins of `joined`, for the hosts' cutting.
scenario::Scenario swarm(int count, std::vector<std::vector<int>> joined = {}) {
  scenario::Scenario sc = scenario::load_scenario(kDiamond);
  sc.agents.count = count;
  sc.events.clear();
  for (auto& ids : joined) {
    scenario::TimedEvent e;
    e.t = 1.0;
    e.event.kind = formation::SwarmEvent::Kind::Join;
    e.event.agents = ids;
    sc.events.push_back(e);
  }
  return sc;
}

}  // namespace

TEST(LaunchPlan, ServicesFirstThenEachAgentHostBesideItsSimAndDgCtlLast) {
  const auto sc = scenario::load_scenario(kDiamond);
  const Plan plan = launch::make_plan(sc, options(kDiamond));
  EXPECT_EQ(names(plan), (std::vector<std::string>{"dg-record", "dg-mapper", "dg-paas", "dg-guidance", "dg-sim-0",
                                                   "dg-agent-0", "dg-sim-1", "dg-agent-1", "dg-sim-2", "dg-agent-2",
                                                   "dg-sim-3", "dg-agent-3", "dg-ctl"}));
  EXPECT_EQ(plan.agent_hosts, 4);
  EXPECT_FALSE(plan.discovery_server);
  EXPECT_EQ(plan.profile, "local");
  for (std::size_t i = 0; i < plan.processes.size(); ++i)
    EXPECT_EQ(plan.processes[i].env, Args{"DG_PARTICIPANT_ID=" + std::to_string(i)}) << plan.processes[i].name;
}

TEST(LaunchPlan, CommandLinesCarryTheScenarioTheRunFolderAndTheDronesLimits) {
  const auto sc = scenario::load_scenario(kDiamond);
  const Plan plan = launch::make_plan(sc, options(kDiamond));
  // An agent host and its dg-sim are named after their drones, every other process after its binary.
  const auto binary = [](const std::string& name) {
    for (const std::string host : {"dg-agent", "dg-sim"})
      if (name.rfind(host + "-", 0) == 0) return host;
    return name;
  };
  for (const auto& p : plan.processes) {
    EXPECT_EQ(p.argv[0], "/opt/dg/bin/" + binary(p.name));
    EXPECT_EQ(Args(p.argv.begin() + 1, p.argv.begin() + 3), (Args{"--log-level", "warn"})) << p.name;
    // Every process that flies a part of the mission flies the run's parameters.
    const bool flies = p.name != "dg-record" && p.name != "dg-ctl";
    EXPECT_EQ(flies, Args(p.argv.begin() + 3, p.argv.begin() + 5) == (Args{"--params", "/tmp/run/params.yaml"}))
        << p.name;
  }
  EXPECT_EQ(plan.params_file, "/tmp/run/params.yaml");
  // The drone's own radius for dg-sim's filter, the default level's planning radius for the planners.
  const std::string r = std::to_string(sc.agents.radius),
                    r_plan = std::to_string(plan.params.planning_radius(sc.agents.radius, sim::kDefaultLevel));
  EXPECT_EQ(args_of(process(plan, "dg-record")), (Args{"--out", "/tmp/run", "--scenario", kDiamond}));
  EXPECT_EQ(args_of(process(plan, "dg-mapper")),
            (Args{"--scenario", kDiamond, "--delivery", "/tmp/run/logs/dg-mapper.delivery.json"}));
  EXPECT_EQ(args_of(process(plan, "dg-paas")), (Args{"--r-agent", r_plan, "--h", std::to_string(sc.h)}));
  EXPECT_EQ(args_of(process(plan, "dg-guidance")),
            (Args{"--r-agent", r_plan, "--delivery", "/tmp/run/logs/dg-guidance.delivery.json"}));
  EXPECT_EQ(plan.clouds_delivery, "/tmp/run/logs/dg-mapper.delivery.json");
  EXPECT_EQ(plan.plans_delivery, "/tmp/run/logs/dg-guidance.delivery.json");
  EXPECT_EQ(args_of(process(plan, "dg-sim-2")),
            (Args{kDiamond, "--odom-rate", std::to_string(50.0), "--r-agent", r, "--a-max",
                  std::to_string(sc.agents.a_max), "--disturbance", sim::to_string(sim::kDefaultLevel), "--id", "2"}));
  EXPECT_EQ(args_of(process(plan, "dg-agent-2")),
            (Args{"--id", "2", "--r-agent", r_plan, "--v-max", std::to_string(sc.agents.v_max), "--a-max",
                  std::to_string(sc.agents.a_max), "--ground-z", std::to_string(sc.world.ground_z()), "--ceiling-z",
                  std::to_string(sc.world.bounds().max().z()), "--lead", "0.050000"}));
  EXPECT_EQ(args_of(process(plan, "dg-ctl")), (Args{"--wait", "30", "start", kDiamond}));
  EXPECT_EQ(process(plan, "dg-agent-2").drones, std::vector<int>{2});
  EXPECT_EQ(process(plan, "dg-sim-2").drones, std::vector<int>{2});
}

// At a level with an error budget the planners keep it around every drone, while dg-sim's filter
// and dg-record keep the drone's own radius.
TEST(LaunchPlan, ThePlannersKeepTheLevelsErrorBudgetAroundEachDrone) {
  const auto sc = scenario::load_scenario(kDiamond);
  auto o = options(kDiamond);
  o.disturbance = sim::Level::Outdoor;
  const Plan plan = launch::make_plan(sc, o);
  const double margin = plan.params.level(sim::Level::Outdoor).margin;
  ASSERT_GT(margin, 0.0);
  const std::string r = std::to_string(sc.agents.radius), r_plan = std::to_string(sc.agents.radius + margin);
  const auto value = [&](const std::string& process_name, const std::string& flag) {
    const Args a = args_of(process(plan, process_name));
    const auto it = std::find(a.begin(), a.end(), flag);
    return it == a.end() || it + 1 == a.end() ? std::string("(none)") : *(it + 1);
  };
  for (const char* planner : {"dg-paas", "dg-guidance", "dg-agent-2"}) EXPECT_EQ(value(planner, "--r-agent"), r_plan);
  EXPECT_EQ(value("dg-sim-2", "--r-agent"), r);
  EXPECT_EQ(value("dg-sim-2", "--disturbance"), "outdoor");
}

TEST(LaunchPlan, TheEnvironmentSaysProfileQosDomainAndTimeScale) {
  const auto sc = scenario::load_scenario(kDiamond);
  auto o = options(kDiamond);
  o.qos = "default";
  o.profile = "lan";
  Plan plan = launch::make_plan(sc, o);
  EXPECT_EQ(plan.env, (Args{"DG_PROFILE=lan", "DG_ENDPOINT_QOS=default", "DG_DOMAIN=42",
                            "DG_TIME_SCALE=" + std::to_string(sc.time_scale)}));
  o.time_scale = 0.25;
  plan = launch::make_plan(sc, o);
  EXPECT_EQ(plan.time_scale, 0.25);
  EXPECT_EQ(plan.env.back(), "DG_TIME_SCALE=0.250000");
  // Odometry at 50 Hz of mission time, whatever the time scale: a slowed mission costs no more per
  // mission second.
  const Args sim = args_of(process(plan, "dg-sim-2"));
  EXPECT_EQ(sim[std::size_t(std::find(sim.begin(), sim.end(), "--odom-rate") - sim.begin()) + 1], std::to_string(12.5));
}

TEST(LaunchPlan, ManyDronesShareAtMostSixHostsOfConsecutiveIds) {
  EXPECT_EQ(launch::agent_hosts(swarm(30), 0),
            (std::vector<std::pair<int, int>>{{0, 4}, {5, 9}, {10, 14}, {15, 19}, {20, 24}, {25, 29}}));
  // Joined ids count too, and a gap in the ids starts a new host.
  EXPECT_EQ(launch::agent_hosts(swarm(3, {{3}, {7, 8}}), 4), (std::vector<std::pair<int, int>>{{0, 3}, {7, 8}}));
  const Plan plan = launch::make_plan(swarm(3, {{3}, {7, 8}}), [] {
    auto o = options(kDiamond);
    o.agents_per_host = 4;
    return o;
  }());
  EXPECT_EQ(names(plan), (std::vector<std::string>{"dg-record", "dg-mapper", "dg-paas", "dg-guidance", "dg-sim-0-3",
                                                   "dg-agent-0-3", "dg-sim-7-8", "dg-agent-7-8", "dg-ctl"}));
  const Args host = args_of(process(plan, "dg-agent-0-3"));
  EXPECT_EQ(Args(host.begin(), host.begin() + 2), (Args{"--ids", "0-3"}));
  EXPECT_EQ(process(plan, "dg-sim-7-8").drones, (std::vector<int>{7, 8}));
  EXPECT_EQ(process(plan, "dg-sim-0-3").host, "d1");
  EXPECT_EQ(process(plan, "dg-agent-7-8").host, "d2");
  EXPECT_EQ(process(plan, "dg-paas").host, "gs");
}

TEST(LaunchPlan, OverALinkLocalBecomesLanAndThePlansLeadCoversTheDelay) {
  const auto sc = scenario::load_scenario(kDiamond);
  auto o = options(kDiamond);
  o.link = "5g-busy";  // 25 ms delay, 10 ms jitter
  o.time_scale = 0.5;
  const Plan plan = launch::make_plan(sc, o);
  EXPECT_EQ(plan.profile, "lan");
  EXPECT_FALSE(plan.discovery_server);
  EXPECT_EQ(plan.env.front(), "DG_PROFILE=lan");
  // 50 ms of solve, three worst one-way delays and a 100 ms repair, in wall time at k = 0.5.
  EXPECT_EQ(args_of(process(plan, "dg-agent-0")).back(), std::to_string(0.05 + 0.5 * 1e-3 * (3 * 35 + 100)));
  o.link = "5g-awful";
  EXPECT_THROW(launch::make_plan(sc, o), launch::PlanError);
}

TEST(LaunchPlan, FiveGOverALinkStartsADiscoveryServerFirst) {
  const auto sc = scenario::load_scenario(kDiamond);
  auto o = options(kDiamond);
  o.link = "5g-good";
  o.profile = "5g";
  const Plan plan = launch::make_plan(sc, o);
  EXPECT_TRUE(plan.discovery_server);
  ASSERT_EQ(plan.processes.front().name, "dg-discovery");
  EXPECT_EQ(plan.processes.front().argv,
            (Args{launch::kDiscoveryServer, "-i", "0", "-l", "10.213.0.1", "-p", "11811"}));
  EXPECT_EQ(plan.processes.front().env, Args{"DG_PARTICIPANT_ID=0"});
  EXPECT_EQ(process(plan, "dg-record").env, Args{"DG_PARTICIPANT_ID=1"});
  EXPECT_NE(std::find(plan.env.begin(), plan.env.end(), "ROS_DISCOVERY_SERVER=10.213.0.1:11811"), plan.env.end());
}

// And only the processes that tell when they are cut off (util::kExitUnheard) are started again
// for it: the agent hosts and their dg-sims, dg-guidance and dg-ctl.
TEST(LaunchPlan, RecorderAndCtlStopFirstCtlEndsTheMissionAndOnlyServicesAndHostsTakeFaults) {
  const Plan plan = launch::make_plan(scenario::load_scenario(kDiamond), options(kDiamond));
  std::vector<std::string> first, faultable, ends, unheard;
  for (const auto& p : plan.processes) {
    if (p.stops_first) first.push_back(p.name);
    if (p.faultable) faultable.push_back(p.name);
    if (p.ends_mission) ends.push_back(p.name);
    if (p.restart_unheard) unheard.push_back(p.name);
  }
  EXPECT_EQ(unheard, (std::vector<std::string>{"dg-guidance", "dg-sim-0", "dg-agent-0", "dg-sim-1", "dg-agent-1",
                                               "dg-sim-2", "dg-agent-2", "dg-sim-3", "dg-agent-3", "dg-ctl"}));
  EXPECT_EQ(first, (std::vector<std::string>{"dg-record", "dg-ctl"}));
  EXPECT_EQ(ends, std::vector<std::string>{"dg-ctl"});
  EXPECT_EQ(faultable,
            (std::vector<std::string>{"dg-mapper", "dg-paas", "dg-guidance", "dg-sim-0", "dg-agent-0", "dg-sim-1",
                                      "dg-agent-1", "dg-sim-2", "dg-agent-2", "dg-sim-3", "dg-agent-3"}));
}

// --viz and --ros2 add their watchers after dg-record, stopped first as it is, never faulted; dg-viz
// on the port, with the scenario, writing its statistics into the run folder.
TEST(LaunchPlan, TheLiveViewAndTheRos2MirrorsWatchBesideTheRecorder) {
  PlanOptions o = options(kDiamond);
  EXPECT_THROW(process(launch::make_plan(scenario::load_scenario(kDiamond), o), "dg-viz"), std::runtime_error);
  o.viz_port = 8799;
  o.ros2 = true;
  const Plan plan = launch::make_plan(scenario::load_scenario(kDiamond), o);
  const auto n = names(plan);
  ASSERT_GE(n.size(), 3u);
  EXPECT_EQ((std::vector<std::string>(n.begin(), n.begin() + 3)),
            (std::vector<std::string>{"dg-record", "dg-viz", "dg-ros2"}));
  const ProcessSpec& viz = process(plan, "dg-viz");
  EXPECT_EQ(viz.argv[0], "/opt/dg/bin/dg-viz");
  EXPECT_EQ(args_of(viz),
            (Args{"--scenario", kDiamond, "--port", "8799", "--stats", "/tmp/run/logs/dg-viz.stats.json"}));
  for (const char* name : {"dg-viz", "dg-ros2"}) {
    EXPECT_TRUE(process(plan, name).stops_first) << name;
    EXPECT_FALSE(process(plan, name).faultable) << name;
  }
}

// --px4: each host's dg-px4 between its dg-sim (flying emulated PX4s) and its agent, for the same
// drones, on the run's parameters; faultable like the host's other processes; never secured.
TEST(LaunchPlan, ThroughPx4EachHostsBridgeStandsBetweenItsSimAndItsAgent) {
  PlanOptions o = options(kDiamond);
  o.px4 = true;
  o.agents_per_host = 2;
  const Plan plan = launch::make_plan(scenario::load_scenario(kDiamond), o);
  EXPECT_EQ(names(plan),
            (std::vector<std::string>{"dg-record", "dg-mapper", "dg-paas", "dg-guidance", "dg-sim-0-1", "dg-px4-0-1",
                                      "dg-agent-0-1", "dg-sim-2-3", "dg-px4-2-3", "dg-agent-2-3", "dg-ctl"}));
  const ProcessSpec& bridge = process(plan, "dg-px4-2-3");
  EXPECT_EQ(bridge.argv[0], "/opt/dg/bin/dg-px4");
  EXPECT_EQ(args_of(bridge), (Args{"--ids", "2-3"}));
  EXPECT_EQ(bridge.argv[4], "/tmp/run/params.yaml");
  EXPECT_EQ(bridge.drones, (std::vector<int>{2, 3}));
  EXPECT_TRUE(bridge.faultable);
  EXPECT_EQ(bridge.nice, -10) << "the setpoints' 50 Hz before the others";
  EXPECT_EQ(process(plan, "dg-agent-2-3").nice, 0);
  for (const char* name : {"dg-sim-0-1", "dg-sim-2-3"}) {
    const Args sim = args_of(process(plan, name));
    EXPECT_EQ(std::count(sim.begin(), sim.end(), std::string("--px4")), 1) << name;
  }
  o.policy = security::Policy::load(security::Policy::default_path());
  EXPECT_THROW(launch::make_plan(scenario::load_scenario(kDiamond), o), launch::PlanError);
}

// --secure: the run's keystore for every process, and each its role's identity, kept on a restart;
// the processes start a second apart (a plain run's at once); a plan that would run plain processes
// beside secured ones is refused.
TEST(LaunchPlan, SecuredEveryProcessHasItsRolesIdentity) {
  PlanOptions o = options(kDiamond);
  o.policy = security::Policy::load(security::Policy::default_path());
  o.agents_per_host = 2;
  const Plan plan = launch::make_plan(scenario::load_scenario(kDiamond), o);
  EXPECT_EQ(plan.keystore, "/tmp/run/keys");
  EXPECT_EQ(plan.start_gap_s, 1.0);
  EXPECT_EQ(launch::make_plan(scenario::load_scenario(kDiamond), options(kDiamond)).start_gap_s, 0.0);
  EXPECT_NE(std::find(plan.env.begin(), plan.env.end(), "DG_KEYSTORE=/tmp/run/keys"), plan.env.end());
  const std::map<std::string, std::string> expected = {
      {"dg-record", "recorder"}, {"dg-mapper", "ground"},       {"dg-paas", "ground"},
      {"dg-guidance", "ground"}, {"dg-sim-0-1", "sim"},         {"dg-agent-0-1", "drone-0-1"},
      {"dg-sim-2-3", "sim"},     {"dg-agent-2-3", "drone-2-3"}, {"dg-ctl", "operator"}};
  for (const auto& [name, identity] : expected) {
    const ProcessSpec& p = process(plan, name);
    EXPECT_EQ(p.identity, identity) << name;
    EXPECT_NE(std::find(p.env.begin(), p.env.end(), "DG_IDENTITY=" + identity), p.env.end()) << name;
  }
  const ProcessSpec again = launch::restarted(process(plan, "dg-guidance"), 40);
  EXPECT_NE(std::find(again.env.begin(), again.env.end(), "DG_IDENTITY=ground"), again.env.end());
  // Never an inherited keystore or identity in a plain run.
  const auto env = launch::child_env({"DG_KEYSTORE=/elsewhere", "DG_IDENTITY=drone-9", "HOME=/root"},
                                     launch::make_plan(scenario::load_scenario(kDiamond), options(kDiamond)), 0);
  for (const auto& kv : env) EXPECT_FALSE(kv.rfind("DG_KEYSTORE=", 0) == 0 || kv.rfind("DG_IDENTITY=", 0) == 0) << kv;
  EXPECT_NE(std::find(env.begin(), env.end(), "HOME=/root"), env.end());
  o.ros2 = true;
  EXPECT_THROW(launch::make_plan(scenario::load_scenario(kDiamond), o), launch::PlanError);
}

TEST(LaunchPlan, FaultsAreSortedByTimeAndMustNameAFaultableProcessBeforeTheTimeLimit) {
  const auto sc = scenario::load_scenario(kDiamond);
  auto o = options(kDiamond);
  o.faults = {"restart:dg-guidance@3", "kill:dg-agent-3@1.5", "stall:dg-paas@2+0.5"};
  const Plan plan = launch::make_plan(sc, o);
  ASSERT_EQ(plan.faults.size(), 3u);
  EXPECT_EQ(plan.faults[0].process, "dg-agent-3");
  EXPECT_EQ(plan.faults[0].t, 1.5);
  EXPECT_EQ(plan.faults[0].kind, launch::Fault::Kind::Kill);
  EXPECT_EQ(plan.faults[1].process, "dg-paas");
  EXPECT_EQ(plan.faults[1].kind, launch::Fault::Kind::Stall);
  EXPECT_EQ(plan.faults[1].t, 2.0);
  EXPECT_EQ(plan.faults[1].stall_s, 0.5);
  EXPECT_EQ(plan.faults[2].process, "dg-guidance");
  EXPECT_EQ(plan.faults[2].kind, launch::Fault::Kind::Restart);
  const std::string late = "kill:dg-mapper@" + std::to_string(sc.time_limit);
  for (const std::string bad : {"kill:dg-agent-9@3", "kill:dg-record@3", "kill:dg-ctl@3", "stop:dg-mapper@3",
                                "kill:dg-mapper", "kill:dg-mapper@-1", "kill:dg-mapper@soon", "kill:dg-mapper@3+1",
                                "stall:dg-mapper@3", "stall:dg-mapper@3+0", "stall:dg-mapper@3+x", late.c_str()}) {
    o.faults = {bad};
    EXPECT_THROW(launch::make_plan(sc, o), launch::PlanError) << bad;
  }
}

TEST(LaunchPlan, ARestartIsTheSameCommandLineUnderANewNameAndParticipantId) {
  const Plan plan = launch::make_plan(scenario::load_scenario(kDiamond), options(kDiamond));
  const ProcessSpec& guidance = process(plan, "dg-guidance");
  const ProcessSpec again = launch::restarted(guidance, 13);
  EXPECT_EQ(again.name, "dg-guidance-restart");
  EXPECT_EQ(again.argv, guidance.argv);
  EXPECT_EQ(again.env, Args{"DG_PARTICIPANT_ID=13"});
  // Past the ids local.xml's peers reach, Fast DDS picks the participant id.
  EXPECT_TRUE(launch::participant_env(120).empty());
  EXPECT_EQ(launch::participant_env(119), Args{"DG_PARTICIPANT_ID=119"});
}

TEST(LaunchPlan, ChildrenInheritTheEnvironmentButThePlansKeysAndTheClock) {
  auto o = options(kDiamond);
  o.link = "5g-good";
  o.profile = "5g";
  const Plan plan = launch::make_plan(scenario::load_scenario(kDiamond), o);
  const Args env = launch::child_env({"HOME=/root", "DG_DOMAIN=7", "DG_PARTICIPANT_ID=3", "DG_MISSION_T0_NS=1",
                                      "ROS_DISCOVERY_SERVER=elsewhere:1", "DG_DOMAINX=kept"},
                                     plan, 123456789);
  std::map<std::string, std::vector<std::string>> values;
  for (const auto& kv : env) values[kv.substr(0, kv.find('='))].push_back(kv.substr(kv.find('=') + 1));
  EXPECT_EQ(values["HOME"], Args{"/root"});
  EXPECT_EQ(values["DG_DOMAINX"], Args{"kept"});
  EXPECT_EQ(values["DG_DOMAIN"], Args{"42"});
  EXPECT_EQ(values["DG_PROFILE"], Args{"5g"});
  EXPECT_EQ(values["ROS_DISCOVERY_SERVER"], Args{"10.213.0.1:11811"});
  EXPECT_EQ(values["DG_MISSION_T0_NS"], Args{"123456789"});
  EXPECT_EQ(values["DG_MISSION_WALL0_NS"], Args{"123456789"});
  EXPECT_EQ(values.count("DG_PARTICIPANT_ID"), 0u);  // each process gets its own
}

namespace {

TEST(LaunchPlan, TheRunsParametersAreTheScenariosUnlessGivenAndSetTheAgentsLead) {
  const auto sc = scenario::load_scenario(kDiamond);
  EXPECT_EQ(dg::params::to_yaml(launch::make_plan(sc, options(kDiamond)).params), dg::params::to_yaml(sc.params));
  auto o = options(kDiamond);
  o.params = sc.params;
  o.params->host.lead_s = 0.08;
  const Plan plan = launch::make_plan(sc, o);
  EXPECT_EQ(plan.params.host.lead_s, 0.08);
  const Args agent = args_of(process(plan, "dg-agent-2"));
  EXPECT_EQ(agent.back(), "0.080000");  // --lead: the solve's, on no link
}

}  // namespace
