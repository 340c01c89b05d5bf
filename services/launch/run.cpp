#include "launch/run.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "launch/supervisor.hpp"
#include "metrics/metrics.hpp"
#include "netem/netns.hpp"
#include "security/make_keystore.hpp"
#include "util/clock.hpp"
#include "util/file.hpp"
#include "util/process.hpp"
#include "util/shm.hpp"

extern char** environ;

namespace dg::launch {

namespace fs = std::filesystem;

namespace {

void write_json(const fs::path& path, const nlohmann::json& j) { util::write_file(path.string(), j.dump(2) + "\n"); }

// metrics.json as dg-record wrote it (the schema of dg-run --inproc), with what only dg-launch
// knows: the wall time, the network and how it delivered. `failed`: the run failed whatever
// dg-record says, for the reason `end` (the mission's end); set also when dg-record wrote nothing
// usable.
nlohmann::json complete_metrics(const Plan& plan, bool& failed, const std::string& end, double wall_seconds) {
  const fs::path file = fs::path(plan.out) / "metrics.json";
  const bool ended_badly = failed;
  nlohmann::json m = metrics::to_json(metrics::Summary{});  // the schema, should dg-record have written nothing
  std::string wrong;
  if (std::ifstream in(file); in) {
    m = nlohmann::json::parse(in, nullptr, false);
  } else {
    wrong = "dg-record wrote no metrics.json";
  }
  if (m.is_discarded()) {
    wrong = file.string() + ": not valid JSON";
    m = metrics::to_json(metrics::Summary{});
  }
  if (!wrong.empty()) {
    spdlog::error("{}", wrong);
    m["failures"].push_back(wrong);
    failed = true;
  }
  if (ended_badly) m["failures"].push_back("the run ended: " + end);
  if (failed) m["success"] = false;
  m["wall_seconds"] = wall_seconds;
  m["network"] = {{"profile", plan.profile}, {"link", plan.link}, {"qos", plan.qos}};
  for (const auto& [key, path] :
       {std::pair<const char*, std::string>{"trajectories", plan.plans_delivery}, {"clouds", plan.clouds_delivery}})
    if (std::ifstream in(path); in) m["network"][key] = nlohmann::json::parse(in, nullptr, false);
  write_json(file, m);
  return m;
}

// --secure: the keystore of this run, one identity per role and drones of the plan. False (logged)
// when dg-keys failed.
bool make_keystore(const Plan& plan) {
  std::set<std::string> enrolled;
  std::vector<std::vector<std::string>> enrollments;
  for (const ProcessSpec& p : plan.processes) {
    if (!enrolled.insert(p.identity).second) continue;
    enrollments.push_back({"--role", p.role});
    if (p.role == "drone")
      enrollments.back().insert(enrollments.back().end(),
                                {"--ids", std::to_string(p.drones.front()) + "-" + std::to_string(p.drones.back())});
  }
  if (!security::make_keystore(plan.keys_tool, plan.keystore, enrollments, plan.out + "/logs/dg-keys.log"))
    return false;
  spdlog::info("--secure: keystore {} with {} identities", plan.keystore, enrolled.size());
  return true;
}

}  // namespace

int fly(const Plan& plan) {
  const fs::path dir = plan.out;
  std::optional<netem::Netns> netns;  // outlives the supervisor: its processes stop first
  if (plan.link != "none") {
    try {
      netns.emplace("dgr", plan.link, plan.agent_hosts, plan.out + "/logs");
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 1;
    }
  }
  if (!plan.keystore.empty() && !make_keystore(plan)) return 1;
  const auto shm_before = util::dds_shm_files();
  std::vector<std::string> inherited;
  for (char** e = environ; *e; ++e) inherited.emplace_back(*e);
  Supervisor sup(child_env(inherited, plan, util::MissionClock::wall_ns()), plan.out + "/logs");
  std::vector<ProcessSpec> specs;  // of sup.processes(), restarts included
  const auto start = [&](const ProcessSpec& spec) -> const Process& {
    std::vector<std::string> argv = spec.argv;
    if (netns) {
      const auto in_host = netns->exec_in(spec.host);
      argv.insert(argv.begin(), in_host.begin(), in_host.end());
    }
    const Process& started = sup.start(spec.name, argv, spec.env, spec.nice);
    specs.push_back(spec);
    return started;
  };
  const auto processes_json = [&] { write_json(dir / "processes.json", sup.to_json()); };
  for (const ProcessSpec& spec : plan.processes) {
    if (plan.start_gap_s > 0.0 && &spec != &plan.processes.front()) {
      util::sleep_while_running(std::chrono::milliseconds(std::lround(1000 * plan.start_gap_s)));
      if (!util::running()) break;
    }
    start(spec);
  }
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<std::size_t> targets;  // of plan.faults, the index of the process each hits
  for (const Fault& f : plan.faults)
    targets.push_back(static_cast<std::size_t>(std::find_if(plan.processes.begin(), plan.processes.end(),
                                                            [&](const ProcessSpec& p) { return p.name == f.process; }) -
                                               plan.processes.begin()));
  processes_json();  // the PIDs, for whoever watches the run
  spdlog::info("{}: {} processes ({} agent host(s)) on domain {} ({}, link {}), time scale {}; run folder {}",
               plan.name, sup.processes().size(), plan.agent_hosts, plan.domain, plan.profile, plan.link,
               plan.time_scale, plan.out);

  // Until dg-ctl reaches the time limit, dg-record says the mission is done, a process fails or a
  // signal arrives.
  std::size_t fired = 0;                       // faults done so far
  std::set<std::size_t> faulted;               // killed on purpose: their end fails nothing
  std::multimap<double, std::size_t> stalled;  // mission time to let each go on
  std::set<std::size_t> replaced;              // started again already
  std::map<std::string, int> respawns;         // per process name
  bool failed = false;
  std::set<std::size_t> ended;  // ended on their own during the mission, and said so
  std::string end;
  while (end.empty()) {
    if (!util::running()) {
      end = "interrupted";
      failed = true;
    } else if (fs::exists(dir / "done.json")) {
      end = "done";
    }
    const double mission_t =
        plan.time_scale * std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    for (auto it = stalled.begin(); it != stalled.end() && it->first <= mission_t;) {
      sup.signal(it->second, SIGCONT);
      spdlog::info("t = {:.2f} s: fault: {} goes on", mission_t, sup.processes()[it->second].name);
      it = stalled.erase(it);
    }
    for (; fired < plan.faults.size() && plan.faults[fired].t <= mission_t; ++fired) {
      const Fault& fault = plan.faults[fired];
      const std::size_t i = targets[fired];
      if (fault.kind == Fault::Kind::Stall) {
        sup.signal(i, SIGSTOP);
        stalled.emplace(fault.t + fault.stall_s, i);
        spdlog::info("t = {:.2f} s: fault: stalled {} (pid {}) for {} s", mission_t, fault.process,
                     sup.processes()[i].pid, fault.stall_s);
        continue;
      }
      sup.signal(i, SIGKILL);
      faulted.insert(i);
      spdlog::info("t = {:.2f} s: fault: killed {} (pid {})", mission_t, fault.process, sup.processes()[i].pid);
      if (fault.kind == Fault::Kind::Restart) {
        replaced.insert(i);
        const auto& again = start(restarted(plan.processes[i], static_cast<int>(specs.size())));
        spdlog::info("t = {:.2f} s: fault: restarted {} as {} (pid {})", mission_t, fault.process, again.name,
                     again.pid);
        processes_json();
      }
    }
    for (std::size_t i : sup.reap()) {
      const auto& p = sup.processes()[i];
      const std::string root = specs[i].name.substr(0, specs[i].name.find("-restart"));
      const bool unheard = specs[i].restart_unheard && p.exit->code == util::kExitUnheard;
      constexpr const char* kCutOff = " (cut off from the swarm, see its log)";
      if ((specs[i].respawn || unheard) && !replaced.count(i) && respawns[root] < kMaxRespawns) {
        ++respawns[root];
        replaced.insert(i);
        ended.insert(i);
        const std::string what =
            fmt::format("{} (pid {}) ended: {}{}", p.name, p.pid, p.exit->describe(), unheard ? kCutOff : "");
        const auto& again = start(restarted(specs[i], static_cast<int>(specs.size())));  // p is stale now
        spdlog::warn("{}; started it again as {} (pid {})", what, again.name, again.pid);
        processes_json();
        continue;
      }
      if (faulted.count(i)) continue;
      if (unheard) {  // restarted kMaxRespawns times already: its drones fly on without it, as gone
        spdlog::warn("{} (pid {}) ended: {}{}; not started again", p.name, p.pid, p.exit->describe(), kCutOff);
        ended.insert(i);
        continue;
      }
      if (specs[i].ends_mission && p.exit->clean()) {
        end = "time limit";
        continue;
      }
      spdlog::error("{} (pid {}) ended unexpectedly: {}; see {}", p.name, p.pid, p.exit->describe(), p.log);
      ended.insert(i);
      end = "a process failed";
      failed = true;
    }
    if (end.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  for (const auto& [t, i] : stalled) sup.signal(i, SIGCONT);  // a stopped process would not hear SIGTERM

  const auto stop_begin = std::chrono::steady_clock::now();
  std::vector<std::size_t> first, rest;
  for (std::size_t i = 0; i < specs.size(); ++i) (specs[i].stops_first ? first : rest).push_back(i);
  sup.stop(first, stop_begin + std::chrono::milliseconds(2000));
  sup.stop(rest, std::max(stop_begin + std::chrono::milliseconds(2500),
                          std::chrono::steady_clock::now() + std::chrono::milliseconds(300)));
  // The mission is over by now: an unclean stop is reported, and the verdict stays dg-record's.
  for (std::size_t i = 0; i < sup.processes().size(); ++i) {
    const auto& p = sup.processes()[i];
    if (!p.exit->clean() && !ended.count(i) && !faulted.count(i))
      spdlog::warn("{} (pid {}) did not stop cleanly: {}; see {}", p.name, p.pid, p.exit->describe(), p.log);
  }
  auto removed = util::remove_stale_dds_shm(shm_before, plan.domain);
  // The discovery server is a participant of domain 0, whatever the run's domain.
  if (plan.discovery_server) removed.merge(util::remove_stale_dds_shm(shm_before, 0));
  if (!removed.empty())
    spdlog::info("removed {} stale Fast DDS shared-memory file(s): {}", removed.size(), fmt::join(removed, " "));
  processes_json();

  const nlohmann::json m = complete_metrics(plan, failed, end, wall_seconds);
  const bool success = m["success"].get<bool>();
  const auto f = [](const nlohmann::json& v) { return v.is_number() ? fmt::format("{:.2f}", v.get<double>()) : "-"; };
  std::string recoveries;
  for (const auto& r : m["recovery"])
    recoveries += fmt::format(" {} {}->{} {} s;", r["kind"].get<std::string>(), r["n_before"].get<int>(),
                              r["n_after"].get<int>(), f(r["seconds"]));
  spdlog::info(
      "{}: {} ({}): collisions obstacle {} agent {}, min clearance {} m, min agent distance {} m, t_f {} s, "
      "recovery{} {:.1f} s wall; run folder {}",
      plan.name, success ? "success" : "FAILED", end, m["collisions"]["obstacle"].dump(),
      m["collisions"]["agent"].dump(), f(m["min_obstacle_clearance"]), f(m["min_agent_distance"]), f(m["t_f"]),
      recoveries.empty() ? " none;" : recoveries, wall_seconds, plan.out);
  for (const auto& why : m.value("failures", nlohmann::json::array()))
    spdlog::error("{}: failed: {}", plan.name, why.get<std::string>());
  return success ? 0 : 1;
}

}  // namespace dg::launch
