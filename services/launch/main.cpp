// dg-launch: a scenario as the processes of design.md §2 — dg-record, dg-mapper, dg-paas, dg-guidance,
// the dg-agent hosts each with a dg-sim of its drones, and `dg-ctl start` — on one mission clock; supervised, stopped
// cleanly, and a run folder like `dg-run --out`: metrics.json (the schema of dg-run --inproc),
// processes.json and logs/<process>.log.
#include <CLI/CLI.hpp>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <optional>

#include "limits/limits.hpp"
#include "dds/node.hpp"
#include "launch/plan.hpp"
#include "launch/run.hpp"
#include "netem/link.hpp"
#include "scenario/scenario.hpp"
#include "util/file.hpp"
#include "util/process.hpp"

using namespace dg;
namespace fs = std::filesystem;

namespace {

struct Options {
  std::string scenario, profile = "local", out, link = "none", qos = "tuned";
  std::vector<std::string> faults;
  std::vector<std::string> respawn = {"dg-guidance"};
  int agents_per_host = 0;  // 0: auto
  std::optional<double> time_scale;
  std::optional<int> domain;
  std::string params_file;
  std::optional<sim::Level> disturbance;
  std::optional<int> viz_port;
  bool ros2 = false, secure = false, px4 = false;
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

std::string stamp() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

// Plans the mission, checks what it needs is here, and flies it; returns the exit code.
int run(const Options& o) {
  std::optional<scenario::Scenario> sc;
  try {
    sc = scenario::load_scenario(o.scenario);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const fs::path dir = o.out.empty() ? fs::path("run") / (sc->name + "-" + stamp()) : fs::path(o.out);
  launch::PlanOptions po;
  po.scenario_file = fs::absolute(o.scenario).string();
  po.bin_dir = bin.string();
  po.out = fs::absolute(dir).string();
  po.profile = o.profile;
  po.link = o.link;
  po.qos = o.qos;
  po.log_level = o.process.log_level;
  po.faults = o.faults;
  if (o.respawn != std::vector<std::string>{"none"})
    po.respawn = o.respawn;
  else
    po.respawn.clear();
  po.agents_per_host = o.agents_per_host;
  po.time_scale = o.time_scale;
  po.disturbance = o.disturbance;
  po.viz_port = o.viz_port;
  po.ros2 = o.ros2;
  po.px4 = o.px4;
  if (o.domain) {
    po.domain = *o.domain;
  } else if (const char* d = std::getenv("DG_DOMAIN"); d && *d) {
    po.domain = std::atoi(d);
  } else {
    po.domain = free_domain();
  }
  launch::Plan plan;
  try {
    po.params = params::load(sc->params, o.params_file);
    if (o.secure) po.policy = security::Policy::load(security::Policy::default_path());
    plan = launch::make_plan(*sc, po);
    if (plan.profile != o.profile)
      spdlog::info("--link {}: DDS profile lan instead of local (shared memory would not cross the link)", o.link);
    dds::load_profile(plan.profile);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (plan.discovery_server && access(launch::kDiscoveryServer, X_OK) != 0) {
    spdlog::error("--link with --profile 5g needs {} (Debian package fastdds-tools)", launch::kDiscoveryServer);
    return 2;
  }
  if (!plan.keys_tool.empty() && access(plan.keys_tool.c_str(), X_OK) != 0) {
    spdlog::error("--secure: {} not found (or not executable) beside dg-launch", plan.keys_tool);
    return 2;
  }
  for (const auto& p : plan.processes)
    if (access(p.argv[0].c_str(), X_OK) != 0) {
      spdlog::error("{} not found (or not executable) beside dg-launch", p.argv[0]);
      return 2;
    }
  std::error_code ec;
  fs::create_directories(dir / "logs", ec);
  if (ec) {
    spdlog::error("--out {}: {}", dir.string(), ec.message());
    return 2;
  }
  // An earlier run's verdict in a reused folder must not end this one.
  for (const char* old : {"done.json", "metrics.json", "processes.json"}) fs::remove(dir / old, ec);
  if (!util::write_file(plan.params_file, params::to_yaml(plan.params))) {
    spdlog::error("{}: cannot write the parameters", plan.params_file);
    return 2;
  }
  if (o.viz_port)
    spdlog::info("live view: open http://127.0.0.1:{}/ (or ws://127.0.0.1:{}/ in Foxglove){}", *o.viz_port, *o.viz_port,
                 plan.link == "none" ? "" : ", inside the ground-station namespace");
  return launch::fly(plan);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dg-launch: flies a scenario as separate processes over DDS (dg-record, dg-mapper, dg-paas, "
      "dg-guidance, dg-agent hosts each with its dg-sim, dg-ctl start), supervises them and writes a run folder.\n"
      "Exit code: 0 success, 1 mission failed or a process failed, 2 bad input."};
  Options o;
  util::add_process_options(app, o.process);
  app.add_option("scenario", o.scenario, "scenario YAML (design.md §6.2)")->required();
  app.add_option("--profile", o.profile, "QoS profile of every process")
      ->check(CLI::IsMember({"local", "lan", "5g"}))
      ->capture_default_str();
  app.add_option("--link", o.link,
                 std::string("link emulation (needs root): ") + netem::kProfileNames +
                     ". Not none: dg-mapper, dg-paas, dg-guidance, dg-record and dg-ctl in a ground-station "
                     "network namespace, each agent host and its dg-sim in one of its own, over deploy/netem/dg-netns; "
                     "profile local "
                     "becomes lan, and 5g gets a discovery server on the ground station")
      ->capture_default_str();
  app.add_option("--qos", o.qos,
                 "endpoint QoS of every process: tuned (the topic table's, design.md §3) or default (Fast DDS's)")
      ->check(CLI::IsMember({"tuned", "default"}))
      ->capture_default_str();
  app.add_option("--out", o.out, "run folder (default run/<scenario>-<date>-<time>)");
  app.add_option("--agents-per-host", o.agents_per_host,
                 "drones per dg-agent process (default: 1, or as many as keep the agent processes at 6)")
      ->check(CLI::Range(1, limits::kMaxAgents));
  app.add_option("--time-scale", o.time_scale, "mission seconds per wall second, in (0, 1] (default: the scenario's)")
      ->check(CLI::Range(1e-3, 1.0));
  app.add_option("--fault", o.faults,
                 "kill:NAME@T: SIGKILL to process NAME (as in processes.json, e.g. dg-agent-3 or dg-mapper) at "
                 "mission time T s; restart:NAME@T: the same, then NAME started again at once as NAME-restart; "
                 "stall:NAME@T+D: SIGSTOP at T, SIGCONT D s later; repeatable. The run is judged as usual: the drones "
                 "that remain must succeed");
  app.add_option("--respawn", o.respawn,
                 "processes started again (as NAME-restart, up to 3 times) when they end during the mission, "
                 "crashed or killed; 'none' for none")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain (default: $DG_DOMAIN, else a free one in 1..99)")
      ->check(CLI::Range(0, 232));
  app.add_option("--viz", o.viz_port,
                 "also run dg-viz on 127.0.0.1:PORT: the mission live in a browser or Foxglove (docs/viz.md)")
      ->expected(0, 1)
      ->default_str("8765")
      ->check(CLI::Range(1, 65535));
  app.add_flag("--ros2", o.ros2, "also run dg-ros2: the swarm as ROS 2 topics (docs/ros2.md)");
  app.add_flag("--px4", o.px4,
               "fly every drone through dg-px4 to an emulated PX4 in its dg-sim, over PX4's uXRCE-DDS topics "
               "(docs/px4.md)");
  app.add_flag("--secure", o.secure,
               "DDS-Security: a keystore in DIR/keys made with dg-keys, every process with its role's identity "
               "(docs/security.md)");
  util::add_params_option(app, o.params_file);
  params::add_disturbance_option(app, o.disturbance,
                                 std::string("the scenario's disturbance: key, else ") +
                                     sim::to_string(sim::kDefaultLevel) + "; given to every dg-sim");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  try {
    util::init_process("dg-launch", o.process);
    return run(o);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
