// dg-launch: a scenario as the processes of DESIGN §2 — dg-record, dg-mapper, dg-paas, dg-guidance,
// the dg-agent hosts each with a dg-sim of its drones, and `dg-ctl start` — on one mission clock; supervised, stopped
// cleanly, and a run folder like `dg-run --out`: metrics.json (the schema of dg-run --inproc),
// processes.json and logs/<process>.log.
#include <CLI/CLI.hpp>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "dds/node.hpp"
#include "launch/supervisor.hpp"
#include "metrics/metrics.hpp"
#include "netem/link.hpp"
#include "netem/netns.hpp"
#include "scenario/scenario.hpp"
#include "util/clock.hpp"
#include "util/file.hpp"
#include "util/process.hpp"
#include "util/shm.hpp"
#include "util/yaml.hpp"

extern char** environ;

using namespace dg;
namespace fs = std::filesystem;

namespace {

// Past this many drones, agents share processes. Every agent process receives every drone's
// odometry, scans and plans: on 2 cores heart20 (30 ids) took 191 CPU-s in 30 agent processes
// against 86 CPU-s in 6 hosts of 5, and only the latter kept up at time scale 0.5.
constexpr int kMaxAgentProcesses = 6;

constexpr const char* kDiscoveryServer = "/usr/bin/fast-discovery-server";  // --link with profile 5g

// --fault kill:NAME@T: process NAME gets SIGKILL at mission time T (s); restart:NAME@T also
// starts it again at once, with the same command line, as process NAME-restart.
struct Fault {
  std::string process;
  double t = 0.0;
  bool restart = false;
};

// "kill:dg-agent-3@4.5", "restart:dg-guidance@3"; nullopt when it is not of that form.
std::optional<Fault> parse_fault(const std::string& text) {
  const auto colon = text.find(':');
  const auto at = text.rfind('@');
  if (colon == std::string::npos || at == std::string::npos || at <= colon + 1) return std::nullopt;
  const std::string kind = text.substr(0, colon);
  if (kind != "kill" && kind != "restart") return std::nullopt;
  char* end = nullptr;
  const double t = std::strtod(text.c_str() + at + 1, &end);
  if (end == text.c_str() + at + 1 || *end != '\0' || !std::isfinite(t) || t < 0.0) return std::nullopt;
  return Fault{text.substr(colon + 1, at - colon - 1), t, kind == "restart"};
}

struct Options {
  std::string scenario, profile = "local", out, link = "none", qos = "tuned";
  std::vector<std::string> faults;
  int agents_per_host = 0;  // 0: auto
  std::optional<double> time_scale;
  std::optional<int> domain;
  util::ProcessOptions process;
};

// The first domain from a pid-derived start whose first participant's discovery port (RTPS:
// 7400 + 250 d + 10) is free on loopback; tests use 100..219, so this stays in 1..99.
int free_domain() {
  for (int i = 0; i < 99; ++i) {
    const int d = 1 + (static_cast<int>(getpid()) + i) % 99;
    const int s = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(7400 + 250 * d + 10));
    const bool free = bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    close(s);
    if (free) return d;
  }
  throw std::runtime_error("no free DDS domain in 1..99 (give --domain)");
}

// "3" or "20-24": a host's ids as dg-agent takes them; its process is dg-agent-<range>.
std::string id_range(const std::pair<int, int>& host) {
  return std::to_string(host.first) + (host.first == host.second ? "" : "-" + std::to_string(host.second));
}

// Every id the scenario ever flies, cut into hosts of up to `per_host` consecutive ids.
std::vector<std::pair<int, int>> agent_hosts(const scenario::Scenario& sc, int per_host) {
  std::set<int> ids;
  for (int i = 0; i < sc.agents.count; ++i) ids.insert(i);
  for (const auto& e : sc.events)
    if (e.event.kind == formation::SwarmEvent::Kind::Join) ids.insert(e.event.agents.begin(), e.event.agents.end());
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

std::string stamp() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

// The children's environment: ours (ROS_DISCOVERY_SERVER as dg-launch set it), with the domain,
// the profile and the one mission clock.
std::vector<std::string> child_env(const std::string& profile, const std::string& qos, int domain, double time_scale) {
  const std::vector<std::string> ours = {"DG_PROFILE=", "DG_ENDPOINT_QOS=", "DG_DOMAIN=", "DG_MISSION_T0_NS=",
                                         "DG_MISSION_WALL0_NS=", "DG_TIME_SCALE=", "DG_PARTICIPANT_ID="};
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (std::none_of(ours.begin(), ours.end(), [&](const std::string& key) { return kv.rfind(key, 0) == 0; }))
      env.push_back(kv);
  }
  const std::int64_t now = util::MissionClock::wall_ns();
  env.push_back("DG_PROFILE=" + profile);
  env.push_back("DG_ENDPOINT_QOS=" + qos);
  env.push_back("DG_DOMAIN=" + std::to_string(domain));
  env.push_back("DG_MISSION_T0_NS=" + std::to_string(now));
  env.push_back("DG_MISSION_WALL0_NS=" + std::to_string(now));
  env.push_back("DG_TIME_SCALE=" + std::to_string(time_scale));
  return env;
}

void write_json(const fs::path& path, const nlohmann::json& j) { util::write_file(path.string(), j.dump(2) + "\n"); }

// Runs the mission; returns the exit code.
int run(const Options& o) {
  // --link: the ground station's processes in one namespace, each agent host in one of its own,
  // over the emulated link (DESIGN §9). local's shared memory would bypass the link, so local
  // becomes lan (multicast discovery on our private bridge); 5g gets a discovery server on the
  // ground station, as deployed.
  const bool linked = o.link != "none";
  std::string profile = o.profile;
  const bool discovery_server = linked && profile == "5g";
  if (linked) {
    if (!netem::find_profile(o.link)) {
      spdlog::error("--link {}: unknown link profile; known: {}", o.link, netem::kProfileNames);
      return 2;
    }
    if (profile == "local") {
      spdlog::info("--link {}: DDS profile lan instead of local (shared memory would not cross the link)", o.link);
      profile = "lan";
    }
    if (discovery_server) {
      if (access(kDiscoveryServer, X_OK) != 0) {
        spdlog::error("--link with --profile 5g needs {} (Debian package fastdds-tools)", kDiscoveryServer);
        return 2;
      }
      setenv("ROS_DISCOVERY_SERVER", (std::string(netem::Netns::kGroundStation) + ":11811").c_str(), 1);
    }
  }
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  std::optional<scenario::Scenario> loaded;
  try {
    loaded = scenario::load_scenario(o.scenario);
    dds::load_profile(profile);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const scenario::Scenario& sc = *loaded;
  for (const char* name : {"dg-record", "dg-sim", "dg-mapper", "dg-paas", "dg-guidance", "dg-agent", "dg-ctl"})
    if (access((bin / name).c_str(), X_OK) != 0) {
      spdlog::error("{} not found (or not executable) beside dg-launch", (bin / name).string());
      return 2;
    }
  const double k = o.time_scale.value_or(sc.time_scale);
  const fs::path dir = o.out.empty() ? fs::path("run") / (sc.name + "-" + stamp()) : fs::path(o.out);
  std::error_code ec;
  fs::create_directories(dir / "logs", ec);
  if (ec) {
    spdlog::error("--out {}: {}", dir.string(), ec.message());
    return 2;
  }
  // An earlier run's verdict in a reused folder must not end this one.
  for (const char* old : {"done.json", "metrics.json", "processes.json"}) fs::remove(dir / old, ec);
  int domain = 0;
  if (o.domain) {
    domain = *o.domain;
  } else if (const char* d = std::getenv("DG_DOMAIN"); d && *d) {
    domain = std::atoi(d);
  } else {
    domain = free_domain();
  }
  const std::string file = fs::absolute(o.scenario).string(), out = fs::absolute(dir).string();
  const auto hosts = agent_hosts(sc, o.agents_per_host);
  const auto num = [](double x) { return std::to_string(x); };

  std::vector<Fault> planned_faults;
  for (const std::string& text : o.faults) {
    const auto fault = parse_fault(text);
    std::set<std::string> names{"dg-mapper", "dg-paas", "dg-guidance"};
    for (const auto& host : hosts) names.insert({"dg-agent-" + id_range(host), "dg-sim-" + id_range(host)});
    if (!fault || !names.count(fault->process) || fault->t >= sc.time_limit) {
      spdlog::error("--fault {}: expected kill:NAME@T or restart:NAME@T, NAME one of this run's dg-mapper, dg-paas, "
                    "dg-guidance, dg-agent or dg-sim hosts, and 0 <= T < the time limit {} s",
                    text, sc.time_limit);
      return 2;
    }
    planned_faults.push_back(*fault);
  }
  std::sort(planned_faults.begin(), planned_faults.end(), [](const Fault& a, const Fault& b) { return a.t < b.t; });

  std::optional<netem::Netns> netns;  // outlives the supervisor: its processes stop first
  if (linked) {
    try {
      netns.emplace("dgr", o.link, static_cast<int>(hosts.size()), out + "/logs");
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 1;
    }
  }
  const auto shm_before = util::dds_shm_files();
  launch::Supervisor sup(child_env(profile, o.qos, domain, k), out + "/logs");
  const auto processes_json = [&] { write_json(dir / "processes.json", sup.to_json()); };
  // The order of the issue: the recorder first so it hears everything, dg-ctl last.
  std::map<std::string, std::vector<std::string>> command_of;  // for restart faults
  // Every process its own participant id, a restarted one a new one (dds::NodeOptions::participant_id:
  // on a killed process's ports a restarted dg-guidance heard none of the transient-local samples).
  // Past the ids local.xml's peers cover, Fast DDS picks.
  int next_participant_id = 0;
  const auto start_process = [&](const std::string& name, const std::vector<std::string>& argv) -> const launch::Process& {
    std::vector<std::string> env;
    if (next_participant_id < dds::kParticipantIds) env.push_back("DG_PARTICIPANT_ID=" + std::to_string(next_participant_id++));
    return sup.start(name, argv, env);
  };
  const auto launch_in = [&](const std::string& host, const std::string& name, std::vector<std::string> argv) {
    if (netns) {
      const auto in_host = netns->exec_in(host);
      argv.insert(argv.begin(), in_host.begin(), in_host.end());
    }
    command_of[name] = argv;
    start_process(name, argv);
  };
  const auto start = [&](const std::string& name, const char* exe, std::vector<std::string> args,
                         const std::string& host = "gs") {
    args.insert(args.begin(), {(bin / exe).string(), "--log-level", o.process.log_level});
    launch_in(host, name, args);
  };
  if (discovery_server)
    launch_in("gs", "dg-discovery",
              {kDiscoveryServer, "-i", "0", "-l", netem::Netns::kGroundStation, "-p", "11811"});
  start("dg-record", "dg-record", {"--out", out, "--scenario", file});
  // The two services the drones' data crosses the link to tell how it arrived (metrics.json "network").
  const std::string clouds_json = out + "/logs/dg-mapper.delivery.json", plans_json = out + "/logs/dg-guidance.delivery.json";
  start("dg-mapper", "dg-mapper", {"--scenario", file, "--delivery", clouds_json});
  start("dg-paas", "dg-paas", {"--r-agent", num(sc.agents.radius), "--h", num(sc.h)});
  start("dg-guidance", "dg-guidance", {"--r-agent", num(sc.agents.radius), "--delivery", plans_json});
  // Over a link a plan must reach the other drones before it departs from the last one:
  // 50 ms of solve, plus the worst one-way delay and one repair (a heartbeat of at most 100 ms and
  // a round trip), in wall time, so times k in mission time.
  const auto link = netem::find_profile(o.link);
  const double lead = 0.05 + k * 1e-3 * (3 * (link->delay_ms + link->jitter_ms) + (linked ? 100 : 0));
  const std::vector<std::string> limits = {"--r-agent", num(sc.agents.radius), "--v-max", num(sc.agents.v_max),
                                           "--a-max", num(sc.agents.a_max), "--ground-z", num(sc.world.ground_z()),
                                           "--lead", num(lead)};
  // Each agent host with a vehicle simulator of its drones beside it, as the autopilot is on board
  // (sim_node::Options::ids). Odometry at 50 Hz: dg-record carries each drone along its velocity
  // between samples (a millimetre over 20 ms at a_max), and at 100 Hz it was most of what the hosts
  // sent over an emulated link.
  for (std::size_t h = 0; h < hosts.size(); ++h) {
    const std::string range = id_range(hosts[h]), netns_host = "d" + std::to_string(h + 1);
    const std::vector<std::string> drones = {hosts[h].first == hosts[h].second ? "--id" : "--ids", range};
    std::vector<std::string> sim = {file, "--odom-rate", "50"}, agent = drones;
    sim.insert(sim.end(), drones.begin(), drones.end());
    agent.insert(agent.end(), limits.begin(), limits.end());
    start("dg-sim-" + range, "dg-sim", sim, netns_host);
    start("dg-agent-" + range, "dg-agent", agent, netns_host);
  }
  start("dg-ctl", "dg-ctl", {"start", file});
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<std::pair<Fault, std::size_t>> faults;  // with the process's index, in time order
  for (const Fault& f : planned_faults) {
    std::size_t i = 0;
    while (sup.processes()[i].name != f.process) ++i;
    faults.emplace_back(f, i);
  }
  std::size_t fired = 0;          // faults done so far
  std::set<std::size_t> faulted;  // killed on purpose: their end fails nothing
  processes_json();  // the PIDs, for whoever watches the run
  spdlog::info("{}: {} processes ({} agent host(s)) on domain {} ({}, link {}), time scale {}; run folder {}", sc.name,
               sup.processes().size(), hosts.size(), domain, profile, o.link, k, out);

  // Until dg-ctl reaches the time limit, dg-record says the mission is done, a process fails or a
  // signal arrives.
  bool failed = false;
  std::set<std::size_t> crashed;  // ended on their own during the mission
  std::string end;
  while (end.empty()) {
    if (!util::running()) {
      end = "interrupted";
      failed = true;
    } else if (fs::exists(dir / "done.json")) {
      end = "done";
    }
    const double mission_t = k * std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    for (; fired < faults.size() && faults[fired].first.t <= mission_t; ++fired) {
      const auto& [fault, i] = faults[fired];
      sup.kill(i);
      faulted.insert(i);
      spdlog::info("t = {:.2f} s: fault: killed {} (pid {})", mission_t, fault.process, sup.processes()[i].pid);
      if (fault.restart) {
        const auto& again = start_process(fault.process + "-restart", command_of.at(fault.process));
        spdlog::info("t = {:.2f} s: fault: restarted {} as {} (pid {})", mission_t, fault.process, again.name, again.pid);
        processes_json();
      }
    }
    for (std::size_t i : sup.reap()) {
      const auto& p = sup.processes()[i];
      if (faulted.count(i)) continue;
      if (p.name == "dg-ctl" && p.exit->clean()) {
        end = "time limit";
        continue;
      }
      spdlog::error("{} (pid {}) ended unexpectedly: {}; see {}", p.name, p.pid, p.exit->describe(), p.log);
      crashed.insert(i);
      end = "a process failed";
      failed = true;
    }
    if (end.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  // dg-ctl and dg-record first: dg-record writes metrics.json while every service is still up, and
  // is not among those that see dozens of participants leave at once — there Fast DDS 2.9 now and
  // then aborts (assertion in PDP::check_remote_participant_liveliness).
  const auto stop_begin = std::chrono::steady_clock::now();
  std::vector<std::size_t> first, rest;
  for (std::size_t i = 0; i < sup.processes().size(); ++i) {
    const auto& name = sup.processes()[i].name;
    (name == "dg-record" || name == "dg-ctl" ? first : rest).push_back(i);
  }
  sup.stop(first, stop_begin + std::chrono::milliseconds(2000));
  sup.stop(rest, std::max(stop_begin + std::chrono::milliseconds(2500),
                          std::chrono::steady_clock::now() + std::chrono::milliseconds(300)));
  // The mission is over by now: an unclean stop is reported, and the verdict stays dg-record's.
  for (std::size_t i = 0; i < sup.processes().size(); ++i) {
    const auto& p = sup.processes()[i];
    if (!p.exit->clean() && !crashed.count(i) && !faulted.count(i))
      spdlog::warn("{} (pid {}) did not stop cleanly: {}; see {}", p.name, p.pid, p.exit->describe(), p.log);
  }
  auto removed = util::remove_stale_dds_shm(shm_before, domain);
  // The discovery server is a participant of domain 0, whatever the run's domain.
  if (discovery_server) removed.merge(util::remove_stale_dds_shm(shm_before, 0));
  if (!removed.empty())
    spdlog::info("removed {} stale Fast DDS shared-memory file(s): {}", removed.size(), fmt::join(removed, " "));
  processes_json();

  nlohmann::json m = metrics::to_json(metrics::Summary{});  // the schema, should dg-record have written nothing
  if (std::ifstream in(dir / "metrics.json"); in) {
    m = nlohmann::json::parse(in, nullptr, false);
  } else {
    spdlog::error("dg-record wrote no metrics.json");
    failed = true;
  }
  if (m.is_discarded()) {
    spdlog::error("{}: not valid JSON", (dir / "metrics.json").string());
    m = metrics::to_json(metrics::Summary{});
    failed = true;
  }
  if (failed) m["success"] = false;
  m["wall_seconds"] = wall_seconds;
  m["network"] = {{"profile", profile}, {"link", o.link}, {"qos", o.qos}};
  for (const auto& [key, path] : {std::pair<const char*, std::string>{"trajectories", plans_json}, {"clouds", clouds_json}})
    if (std::ifstream in(path); in) m["network"][key] = nlohmann::json::parse(in, nullptr, false);
  write_json(dir / "metrics.json", m);

  const bool success = m["success"].get<bool>();
  const auto f = [](const nlohmann::json& v) { return v.is_number() ? fmt::format("{:.2f}", v.get<double>()) : "-"; };
  std::string recoveries;
  for (const auto& r : m["recovery"])
    recoveries += fmt::format(" {} {}->{} {} s;", r["kind"].get<std::string>(), r["n_before"].get<int>(),
                              r["n_after"].get<int>(), f(r["seconds"]));
  spdlog::info("{}: {} ({}): collisions obstacle {} agent {}, min clearance {} m, min agent distance {} m, t_f {} s, "
               "recovery{} {:.1f} s wall; run folder {}",
               sc.name, success ? "success" : "FAILED", end, m["collisions"]["obstacle"].dump(),
               m["collisions"]["agent"].dump(), f(m["min_obstacle_clearance"]), f(m["min_agent_distance"]), f(m["t_f"]),
               recoveries.empty() ? " none;" : recoveries, wall_seconds, out);
  return success ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dg-launch: flies a scenario as separate processes over DDS (dg-record, dg-mapper, dg-paas, "
               "dg-guidance, dg-agent hosts each with its dg-sim, dg-ctl start), supervises them and writes a run folder.\n"
               "Exit code: 0 success, 1 mission failed or a process failed, 2 bad input."};
  Options o;
  util::add_process_options(app, o.process);
  app.add_option("scenario", o.scenario, "scenario YAML (DESIGN §7.2)")->required();
  app.add_option("--profile", o.profile, "QoS profile of every process")
      ->check(CLI::IsMember({"local", "lan", "5g"}))
      ->capture_default_str();
  app.add_option("--link", o.link,
                 std::string("link emulation (needs root): ") + netem::kProfileNames +
                     ". Not none: dg-mapper, dg-paas, dg-guidance, dg-record and dg-ctl in a ground-station "
                     "network namespace, each agent host and its dg-sim in one of its own, over deploy/netem/dg-netns; profile local "
                     "becomes lan, and 5g gets a discovery server on the ground station")
      ->capture_default_str();
  app.add_option("--qos", o.qos, "endpoint QoS of every process: tuned (the topic table's, DESIGN §4) or default (Fast DDS's)")
      ->check(CLI::IsMember({"tuned", "default"}))
      ->capture_default_str();
  app.add_option("--out", o.out, "run folder (default run/<scenario>-<date>-<time>)");
  app.add_option("--agents-per-host", o.agents_per_host,
                 "drones per dg-agent process (default: 1, or as many as keep the agent processes at 6)")
      ->check(CLI::PositiveNumber);
  app.add_option("--time-scale", o.time_scale, "mission seconds per wall second, in (0, 1] (default: the scenario's)")
      ->check(CLI::Range(1e-3, 1.0));
  app.add_option("--fault", o.faults,
                 "kill:NAME@T: SIGKILL to process NAME (as in processes.json, e.g. dg-agent-3 or dg-mapper) at "
                 "mission time T s; restart:NAME@T: the same, then NAME started again at once as NAME-restart; "
                 "repeatable. The run is judged as usual: the drones that remain must succeed");
  app.add_option("--domain", o.domain, "DDS domain (default: $DG_DOMAIN, else a free one in 1..99)")
      ->check(CLI::Range(0, 232));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    util::init_process("dg-launch", o.process);
    return run(o);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
