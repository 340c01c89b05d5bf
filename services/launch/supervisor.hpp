#pragma once
// The child processes of dg-launch: started with a given environment, each in a process group of
// its own (a Ctrl-C in the terminal reaches dg-launch only, which stops them in order) and with
// stdout and stderr in a log file; reaped with their resource usage; stopped by PID — SIGTERM, a
// grace period, then SIGKILL. If dg-launch itself dies, the kernel sends every child SIGTERM
// (PR_SET_PDEATHSIG), so none is left orphaned.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dg::launch {

// How a process ended.
struct ExitStatus {
  int code = -1;   // exit code, or -1 when a signal ended it
  int signal = 0;  // the signal that ended it, else 0
  bool clean() const { return code == 0; }
  std::string describe() const;  // "exit 0", "exit 3", "signal 9 (Killed)"
};

struct Process {
  std::string name;  // also the log file's name: <log_dir>/<name>.log
  pid_t pid = -1;
  std::string log;
  std::vector<std::string> env;    // what it got beyond the common environment
  std::optional<ExitStatus> exit;  // set once reaped
  double max_rss_mb = 0.0;         // from wait4's rusage, once reaped
  double cpu_seconds = 0.0;        // user + system, likewise
};

class Supervisor {
 public:
  // env: "KEY=VALUE" strings, the whole environment of every child.
  Supervisor(std::vector<std::string> env, std::string log_dir);
  ~Supervisor();  // stops whatever still runs (grace 1 s)
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // argv[0] is the executable's path; `env` is added to the common environment; `nice` its nice
  // value (one below 0 needs root: without, a warning, and it runs at 0). Throws
  // std::runtime_error when the log cannot be opened or the process cannot be created (a failing
  // exec shows up as exit 127).
  const Process& start(const std::string& name, const std::vector<std::string>& argv,
                       const std::vector<std::string>& env = {}, int nice = 0);

  // Reaps, without blocking, every child that ended since the last call; returns their indices
  // into processes().
  std::vector<std::size_t> reap();
  // `sig` to process i's group, if it still runs: a scripted fault (SIGKILL: what a power cut
  // does; SIGSTOP and SIGCONT: a stall).
  void signal(std::size_t i, int sig);
  // SIGTERM to every still running process of `indices`, waits until `deadline`, SIGKILLs the
  // survivors and reaps them.
  void stop(const std::vector<std::size_t>& indices, std::chrono::steady_clock::time_point deadline);

  const std::vector<Process>& processes() const { return processes_; }
  // [{name, pid, env, exit: {code, signal} or null, max_rss_mb, cpu_seconds, log}]
  nlohmann::json to_json() const;

 private:
  bool reap_one(std::size_t i, bool block);

  std::vector<std::string> env_;
  std::string log_dir_;
  std::vector<Process> processes_;
};

}  // namespace dg::launch
