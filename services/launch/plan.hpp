#pragma once
// What dg-launch starts for a scenario, in which order and with which command lines: a pure
// function of the scenario and the options, which starts nothing (launch/run.hpp flies a plan).
//
// The order of design.md §2: dg-record first so it hears everything, then dg-mapper, dg-paas,
// dg-guidance, each agent host with the dg-sim of its drones beside it (the autopilot is on board;
// with --px4 their dg-px4 between the two),
// and `dg-ctl start` last, once every reader of the scenario's events is up.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "params/params.hpp"
#include "security/policy.hpp"
#include "scenario/scenario.hpp"

namespace dg::launch {

// Past this many drones, agents share processes. Every agent process receives every drone's
// odometry, scans and plans: on 2 cores heart20 (30 ids) took 191 CPU-s in 30 agent processes
// against 86 CPU-s in 6 hosts of 5, and only the latter kept up at time scale 0.5.
constexpr int kMaxAgentProcesses = 6;

constexpr int kMaxRespawns = 3;  // per process: a service that cannot start is not retried for ever

constexpr const char* kDiscoveryServer = "/usr/bin/fast-discovery-server";  // --link with profile 5g

// --fault kill:NAME@T: process NAME gets SIGKILL at mission time T (s); restart:NAME@T also
// starts it again at once, with the same command line, as process NAME-restart; stall:NAME@T+D
// stops it (SIGSTOP) at T and lets it go on (SIGCONT) D s later, as a starved CPU or a swapping
// machine would.
struct Fault {
  enum class Kind { Kill, Restart, Stall };
  std::string process;
  double t = 0.0;
  Kind kind = Kind::Kill;
  double stall_s = 0.0;  // Stall only
};

// "kill:dg-agent-3@4.5", "restart:dg-guidance@3", "stall:dg-paas@3+3"; nullopt when it is not of
// that form.
std::optional<Fault> parse_fault(const std::string& text);

struct PlanOptions {
  std::string scenario_file;  // absolute: the children run with their own working directory
  std::string bin_dir;        // where dg-record, dg-agent, ... are (beside dg-launch)
  std::string out;            // the run folder, absolute
  std::string profile = "local", link = "none", qos = "tuned", log_level = "info";
  std::vector<std::string> faults;                     // --fault texts
  std::vector<std::string> respawn = {"dg-guidance"};  // names of faultable processes
  int agents_per_host = 0;                             // 0: as many as keep the agent processes at kMaxAgentProcesses
  std::optional<double> time_scale;                    // default: the scenario's
  int domain = 0;
  std::optional<params::Params> params;   // what every process flies; default: the scenario's
  std::optional<sim::Level> disturbance;  // what the dg-sims fly; default: the scenario's
  std::optional<int> viz_port;            // dg-viz's, when it runs
  bool ros2 = false;                      // dg-ros2 runs
  // --px4: each host's drones fly through a dg-px4 beside their agent, to the emulated PX4s of
  // their dg-sim (--px4), which stand in for PX4 SITL (docs/px4.md).
  bool px4 = false;
  // --secure: every process a DDS-Security identity of this policy's roles (docs/security.md).
  std::optional<security::Policy> policy;
};

struct ProcessSpec {
  std::string name;               // as in processes.json; its log is logs/<name>.log
  std::vector<std::string> argv;  // argv[0] is the executable's path
  std::vector<std::string> env;   // beyond the mission's environment (Plan::env)
  std::string host = "gs";        // with --link: the network namespace host, "gs" or "d1", "d2", ...
  std::vector<int> drones;        // the drones an agent host or its dg-sim flies
  bool faultable = false;         // --fault may kill (and restart) it
  // Started again (as NAME-restart, at most kMaxRespawns times) when it ends during the mission,
  // whatever ended it: --respawn.
  bool respawn = false;
  // Started again likewise when it exits with util::kExitUnheard: a dg-agent whose plans the ground
  // does not hear, a dg-sim whose drones get no plan, a dg-guidance that hears no dg-paas, a dg-ctl
  // whose scenario no dg-paas acknowledged. A new participant mends it (a secured key exchange
  // that never completed).
  bool restart_unheard = false;
  // Stopped before the others: dg-record writes metrics.json while every service is still up,
  // and it is not among those that see dozens of participants leave at once — there Fast DDS 2.9
  // now and then aborts (assertion in PDP::check_remote_participant_liveliness).
  bool stops_first = false;
  bool ends_mission = false;  // its clean exit is the time limit (dg-ctl start)
  // --secure: its role in the policy and its identity (drone-3-7, ground, ...), as dg-keys names it.
  std::string role, identity;
  // Its nice value: dg-px4's setpoints must keep their 50 Hz on a machine the whole swarm shares,
  // as the PX4 bridge's unit (dg-px4@.service, Nice=) gives it on a drone.
  int nice = 0;
};

struct Plan {
  std::string name;     // the scenario's
  std::string out;      // the run folder, absolute
  std::string profile;  // the DDS profile the processes use: with --link, local becomes lan
  std::string link, qos;
  int domain = 0;
  double time_scale = 1.0;
  double time_limit = 0.0;        // the scenario's, in mission seconds
  bool discovery_server = false;  // --link with 5g: dg-discovery runs on the ground station
  std::string keystore;           // --secure: DIR/keys, which run.cpp fills with keys_tool; empty: plain
  double start_gap_s = 0.0;       // wall seconds between process starts (a secured run's, plan.cpp)
  std::string keys_tool;          // --secure: dg-keys beside dg-launch
  int agent_hosts = 0;            // with --link, namespaces d1..d<agent_hosts>
  // "KEY=VALUE" every process gets over the inherited environment; the mission clock's start is
  // added when the mission starts (child_env).
  std::vector<std::string> env;
  std::vector<ProcessSpec> processes;  // in start order
  std::vector<Fault> faults;           // in time order, each naming a faultable process
  // Where dg-mapper and dg-guidance write how the drones' data reached them (metrics.json "network").
  std::string clouds_delivery, plans_delivery;
  // What every process flies, written to params_file before the first starts and given to each
  // with --params, so the run folder says what flew.
  params::Params params;
  std::string params_file;
};

// Bad input: an unknown link profile or a fault that does not fit the run (dg-launch exits 2).
struct PlanError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Every id the scenario ever flies, cut into hosts of up to `per_host` consecutive ids (0: as many
// as keep the hosts at kMaxAgentProcesses); each is a [first, last] range.
std::vector<std::pair<int, int>> agent_hosts(const scenario::Scenario& sc, int per_host);

// Throws PlanError.
Plan make_plan(const scenario::Scenario& sc, const PlanOptions& options);

// The env of the `participant`-th process started (restarts count): its own RTPS participant id,
// never reused, since with shared memory a new process on a killed one's ports takes its segment
// over while the others keep writing into the old one, and a restarted dg-guidance heard none of
// the transient-local samples. Past the ids local.xml's peers cover, none: Fast DDS picks.
std::vector<std::string> participant_env(int participant);
// The same, and a secured process's DG_IDENTITY.
std::vector<std::string> process_env(int participant, const ProcessSpec& spec);

// `spec` started again by a restart fault, as the `participant`-th process: the same command line.
ProcessSpec restarted(const ProcessSpec& spec, int participant);

// The children's environment: `inherited` ("KEY=VALUE") without whatever the plan, the mission
// clock or a process's participant id sets, then the plan's env and the clock starting at t0_ns.
std::vector<std::string> child_env(const std::vector<std::string>& inherited, const Plan& plan, std::int64_t t0_ns);

}  // namespace dg::launch
