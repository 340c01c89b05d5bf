#include "launch/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include <spdlog/fmt/fmt.h>

#include "dds/node.hpp"  // kParticipantIds only: a plan creates no participant
#include "netem/link.hpp"
#include "netem/netns.hpp"

namespace dg::launch {

namespace {

constexpr double kOdometryHz = 50.0;  // per mission second, each drone (below)
// dg-px4's priority, as deploy/systemd/dg-px4@.service's Nice=: at 0, beside 30 drones' processes
// on 2 cores, heart20's setpoint intervals reached a p99 of 26.7 ms; at -10, 24.4 at worst.
constexpr int kBridgeNice = -10;
// Seconds between two processes' starts in a secured run. Fast DDS 2.9.1 lets some pairs of
// participants that all start at once never exchange their keys (security.md): 20 secured
// participants started together over UDP on one host all stayed deaf for 30 s, started 0.5 or 1 s
// apart all heard within seconds.
constexpr double kSecuredStartGap = 1.0;

// "3" or "20-24": a host's ids as dg-agent takes them; its process is dg-agent-<range>.
std::string id_range(const std::pair<int, int>& host) {
  return std::to_string(host.first) + (host.first == host.second ? "" : "-" + std::to_string(host.second));
}

std::string num(double x) { return std::to_string(x); }

}  // namespace

std::optional<Fault> parse_fault(const std::string& text) {
  const auto colon = text.find(':');
  const auto at = text.rfind('@');
  if (colon == std::string::npos || at == std::string::npos || at <= colon + 1) return std::nullopt;
  const std::string kind = text.substr(0, colon);
  const std::map<std::string, Fault::Kind> kinds = {
      {"kill", Fault::Kind::Kill}, {"restart", Fault::Kind::Restart}, {"stall", Fault::Kind::Stall}};
  if (!kinds.count(kind)) return std::nullopt;
  Fault fault{text.substr(colon + 1, at - colon - 1), 0.0, kinds.at(kind)};
  // A non-negative finite number from `from`, ending at `stop` (or the text's end when stop is 0).
  const auto number = [](const char* from, char stop) -> std::optional<double> {
    char* end = nullptr;
    const double x = std::strtod(from, &end);
    if (end == from || *end != stop || !std::isfinite(x) || x < 0.0) return std::nullopt;
    return x;
  };
  const bool stall = fault.kind == Fault::Kind::Stall;
  const auto t = number(text.c_str() + at + 1, stall ? '+' : '\0');
  if (!t) return std::nullopt;
  fault.t = *t;
  if (stall) {
    const auto d = number(text.c_str() + text.find('+', at) + 1, '\0');
    if (!d || *d <= 0.0) return std::nullopt;
    fault.stall_s = *d;
  }
  return fault;
}

std::vector<std::pair<int, int>> agent_hosts(const scenario::Scenario& sc, int per_host) {
  const std::vector<int> ids = sc.ids();
  if (per_host <= 0) per_host = (static_cast<int>(ids.size()) + kMaxAgentProcesses - 1) / kMaxAgentProcesses;
  std::vector<std::pair<int, int>> hosts;
  for (int id : ids) {
    if (!hosts.empty() && hosts.back().second == id - 1 && hosts.back().second - hosts.back().first + 1 < per_host)
      hosts.back().second = id;
    else
      hosts.emplace_back(id, id);
  }
  return hosts;
}

Plan make_plan(const scenario::Scenario& sc, const PlanOptions& o) {
  // --link: the ground station's processes in one namespace, each agent host in one of its own,
  // over the emulated link (design.md §8). local's shared memory would bypass the link, so local
  // becomes lan (multicast discovery on our private bridge); 5g gets a discovery server on the
  // ground station, as deployed.
  const auto link = netem::find_profile(o.link);
  if (!link) throw PlanError("--link " + o.link + ": unknown link profile; known: " + netem::kProfileNames);
  const bool linked = o.link != "none";
  Plan plan;
  plan.name = sc.name;
  plan.out = o.out;
  plan.profile = linked && o.profile == "local" ? "lan" : o.profile;
  plan.link = o.link;
  plan.qos = o.qos;
  plan.domain = o.domain;
  plan.time_scale = o.time_scale.value_or(sc.time_scale);
  plan.time_limit = sc.time_limit;
  plan.discovery_server = linked && plan.profile == "5g";
  plan.params = o.params.value_or(sc.params);
  plan.params_file = o.out + "/params.yaml";
  plan.env = {"DG_PROFILE=" + plan.profile, "DG_ENDPOINT_QOS=" + plan.qos, "DG_DOMAIN=" + std::to_string(plan.domain),
              "DG_TIME_SCALE=" + std::to_string(plan.time_scale)};
  if (plan.discovery_server)
    plan.env.push_back(std::string("ROS_DISCOVERY_SERVER=") + netem::Netns::kGroundStation + ":11811");
  const auto hosts = agent_hosts(sc, o.agents_per_host);
  plan.agent_hosts = static_cast<int>(hosts.size());

  if (o.policy) {
    if (plan.discovery_server)
      throw PlanError("--secure: not with a discovery server (--link with --profile 5g): it runs plain");
    if (o.ros2) throw PlanError("--secure: not with --ros2, whose mirrors are for plain ROS 2 tools");
    // PX4's uXRCE-DDS Agent speaks plain DDS: its topics have no place in the roles policy.
    if (o.px4) throw PlanError("--secure: not with --px4, whose PX4 topics are plain as PX4's Agent writes them");
    plan.keystore = o.out + "/keys";
    plan.start_gap_s = kSecuredStartGap;
    plan.keys_tool = o.bin_dir + "/dg-keys";
    plan.env.push_back("DG_KEYSTORE=" + plan.keystore);
  }
  // The role of each process in the policy (deploy/security/policy.yaml).
  const auto role_of = [](const std::string& name) -> std::string {
    if (name == "dg-record" || name == "dg-viz") return "recorder";
    if (name == "dg-mapper" || name == "dg-paas" || name == "dg-guidance") return "ground";
    if (name == "dg-ctl") return "operator";
    if (name.rfind("dg-sim-", 0) == 0) return "sim";
    if (name.rfind("dg-agent-", 0) == 0) return "drone";
    throw PlanError("--secure: no role for " + name);
  };
  const auto add = [&](ProcessSpec spec) {
    if (o.policy) {
      spec.role = role_of(spec.name);
      spec.identity =
          security::participant_name(*o.policy, spec.role, spec.role == "drone" ? spec.drones : std::vector<int>{});
    }
    spec.env = process_env(static_cast<int>(plan.processes.size()), spec);
    plan.processes.push_back(std::move(spec));
  };
  const auto service = [&](const std::string& name, const std::string& exe, std::vector<std::string> args) {
    ProcessSpec spec;
    spec.name = name;
    spec.argv = {o.bin_dir + "/" + exe, "--log-level", o.log_level};
    spec.argv.insert(spec.argv.end(), args.begin(), args.end());
    return spec;
  };
  // A process that flies a part of the mission flies the run's parameters.
  const auto flying = [&](const std::string& name, const std::string& exe, std::vector<std::string> args) {
    args.insert(args.begin(), {"--params", plan.params_file});
    return service(name, exe, std::move(args));
  };
  if (plan.discovery_server) {
    ProcessSpec spec;
    spec.name = "dg-discovery";
    spec.argv = {kDiscoveryServer, "-i", "0", "-l", netem::Netns::kGroundStation, "-p", "11811"};
    add(spec);
  }
  const std::string& file = o.scenario_file;
  ProcessSpec record = service("dg-record", "dg-record", {"--out", o.out, "--scenario", file});
  record.stops_first = true;
  add(record);
  if (o.viz_port) {
    ProcessSpec viz = service(
        "dg-viz", "dg-viz",
        {"--scenario", file, "--port", std::to_string(*o.viz_port), "--stats", o.out + "/logs/dg-viz.stats.json"});
    viz.stops_first = true;  // as dg-record: it ends while the swarm it watches is still there
    add(viz);
  }
  if (o.ros2) {
    ProcessSpec ros2 = service("dg-ros2", "dg-ros2", {});
    ros2.stops_first = true;
    add(ros2);
  }
  plan.clouds_delivery = o.out + "/logs/dg-mapper.delivery.json";
  plan.plans_delivery = o.out + "/logs/dg-guidance.delivery.json";
  ProcessSpec mapper = flying("dg-mapper", "dg-mapper", {"--scenario", file, "--delivery", plan.clouds_delivery});
  // The planners keep the level's error budget around each drone; dg-record counts at r_a itself.
  const sim::Level level = o.disturbance.value_or(sc.disturbance);
  const std::string r_plan = num(plan.params.planning_radius(sc.agents.radius, level));
  ProcessSpec paas = flying("dg-paas", "dg-paas", {"--r-agent", r_plan, "--h", num(sc.h)});
  ProcessSpec guidance = flying("dg-guidance", "dg-guidance", {"--r-agent", r_plan, "--delivery", plan.plans_delivery});
  guidance.restart_unheard = true;
  for (ProcessSpec* s : {&mapper, &paas, &guidance}) {
    s->faultable = true;
    add(*s);
  }
  // Over a link a plan must reach the other drones before it departs from the last one:
  // the solve (agent.lead_s), plus the worst one-way delay and one repair (a heartbeat of at most 100 ms and
  // a round trip), in wall time, so times k in mission time.
  const double lead =
      plan.params.host.lead_s + plan.time_scale * 1e-3 * (3 * (link->delay_ms + link->jitter_ms) + (linked ? 100 : 0));
  const std::vector<std::string> limits = {"--r-agent",   r_plan,
                                           "--v-max",     num(sc.agents.v_max),
                                           "--a-max",     num(sc.agents.a_max),
                                           "--ground-z",  num(sc.world.ground_z()),
                                           "--ceiling-z", num(sc.world.bounds().max().z()),
                                           "--lead",      num(lead)};
  // Odometry at 50 Hz of mission time: dg-record carries each drone along its velocity between
  // samples (a millimetre over 20 ms at a_max), and at 100 Hz it was most of what the hosts sent
  // over an emulated link. At 50 Hz of wall time, a slowed mission of 200 drones spent most of
  // the 2 cores on odometry that every dg-sim's guards hear: half the CPU at 0.1 x real time.
  for (std::size_t h = 0; h < hosts.size(); ++h) {
    const std::string range = id_range(hosts[h]);
    const std::vector<std::string> drones = {hosts[h].first == hosts[h].second ? "--id" : "--ids", range};
    std::vector<std::string> sim_args = {file,
                                         "--odom-rate",
                                         num(kOdometryHz * plan.time_scale),
                                         "--r-agent",
                                         num(sc.agents.radius),
                                         "--a-max",
                                         num(sc.agents.a_max),
                                         "--disturbance",
                                         sim::to_string(level)},
                             agent_args = drones;
    sim_args.insert(sim_args.end(), drones.begin(), drones.end());
    agent_args.insert(agent_args.end(), limits.begin(), limits.end());
    if (o.px4) sim_args.push_back("--px4");
    ProcessSpec sim = flying("dg-sim-" + range, "dg-sim", sim_args);
    ProcessSpec bridge = flying("dg-px4-" + range, "dg-px4", drones);
    bridge.nice = kBridgeNice;
    ProcessSpec agent = flying("dg-agent-" + range, "dg-agent", agent_args);
    agent.restart_unheard = true;
    sim.restart_unheard = !o.px4;
    std::vector<ProcessSpec*> host = {&sim, &agent};
    if (o.px4) host.insert(host.begin() + 1, &bridge);
    for (ProcessSpec* s : host) {
      s->host = "d" + std::to_string(h + 1);
      for (int id = hosts[h].first; id <= hosts[h].second; ++id) s->drones.push_back(id);
      s->faultable = true;
      add(*s);
    }
  }
  // dg-ctl waits for dg-paas's readers, which a secured run's authentication (or a slow link) can
  // hold up beyond dg-ctl's default of 5 s.
  ProcessSpec ctl = service("dg-ctl", "dg-ctl", {"--wait", "30", "start", file});
  ctl.restart_unheard = true;
  ctl.stops_first = true;
  ctl.ends_mission = true;
  add(ctl);

  for (const std::string& text : o.faults) {
    const auto fault = parse_fault(text);
    const auto target = std::find_if(plan.processes.begin(), plan.processes.end(), [&](const ProcessSpec& p) {
      return fault && p.faultable && p.name == fault->process;
    });
    if (target == plan.processes.end() || fault->t >= sc.time_limit)
      throw PlanError(
          fmt::format("--fault {}: expected kill:NAME@T, restart:NAME@T or stall:NAME@T+D, NAME one of this run's "
                      "dg-mapper, dg-paas, dg-guidance, dg-agent or dg-sim hosts, and 0 <= T < the time "
                      "limit {} s, D > 0",
                      text, sc.time_limit));
    plan.faults.push_back(*fault);
  }
  std::sort(plan.faults.begin(), plan.faults.end(), [](const Fault& a, const Fault& b) { return a.t < b.t; });
  for (const std::string& name : o.respawn) {
    const auto target = std::find_if(plan.processes.begin(), plan.processes.end(),
                                     [&](const ProcessSpec& p) { return p.faultable && p.name == name; });
    if (target == plan.processes.end())
      throw PlanError(
          fmt::format("--respawn {}: not one of this run's dg-mapper, dg-paas, dg-guidance, dg-agent "
                      "or dg-sim hosts",
                      name));
    target->respawn = true;
  }
  return plan;
}

std::vector<std::string> participant_env(int participant) {
  if (participant >= dds::kParticipantIds) return {};
  return {"DG_PARTICIPANT_ID=" + std::to_string(participant)};
}

std::vector<std::string> process_env(int participant, const ProcessSpec& spec) {
  auto env = participant_env(participant);
  if (!spec.identity.empty()) env.push_back("DG_IDENTITY=" + spec.identity);
  return env;
}

ProcessSpec restarted(const ProcessSpec& spec, int participant) {
  ProcessSpec again = spec;
  again.name += "-restart";
  again.env = process_env(participant, spec);
  return again;
}

std::vector<std::string> child_env(const std::vector<std::string>& inherited, const Plan& plan, std::int64_t t0_ns) {
  std::vector<std::string> set = plan.env;
  set.push_back("DG_MISSION_T0_NS=" + std::to_string(t0_ns));
  set.push_back("DG_MISSION_WALL0_NS=" + std::to_string(t0_ns));
  const auto key = [](const std::string& kv) { return kv.substr(0, kv.find('=') + 1); };
  // A keystore and an identity are the plan's to give (--secure), never inherited.
  std::set<std::string> ours = {"DG_PARTICIPANT_ID=", "DG_KEYSTORE=", "DG_IDENTITY="};
  for (const auto& kv : set) ours.insert(key(kv));
  std::vector<std::string> env;
  for (const auto& kv : inherited)
    if (!ours.count(key(kv))) env.push_back(kv);
  env.insert(env.end(), set.begin(), set.end());
  return env;
}

}  // namespace dg::launch
