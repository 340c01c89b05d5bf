#pragma once
// What every process of deformguide does the same way: a named spdlog logger with --log-level, and
// an orderly stop on SIGINT/SIGTERM (the main loop polls `running()` and tears down its DDS entities).
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "util/seed.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace dg::util {

struct ProcessOptions {
  std::string log_level = "info";
};

// Adds --log-level to `app`.
void add_process_options(CLI::App& app, ProcessOptions& options);
// Parses the command line: nothing to go on with, else the exit code: 0 after --help, 2 for a bad
// command line (the message, naming the option, printed as CLI11 prints it).
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);
// Adds `--id N` and `--ids A-B` (one or the other) for the drones a process serves, into `ids` in
// increasing order; `what` says what it does with them. Ids beyond limits::kMaxAgentId, and more
// than limits::kMaxAgents drones, are parse errors.
void add_drone_options(CLI::App& app, std::vector<int>& ids, const std::string& what);

// Adds `--seeds A-B` (or `N`): the seeds a benchmark flies, into `seeds`; `what` says what each
// seed is flown as. What parse_seed_range refuses is a parse error naming --seeds.
CLI::Option* add_seeds_option(CLI::App& app, std::optional<SeedRange>& seeds, const std::string& what);

// Adds --params FILE: a parameter file over the shipped defaults (params/params.hpp) into `file`.
void add_params_option(CLI::App& app, std::string& file);

// Installs the default logger named `name` (to stderr) at the chosen level, and the signal handlers.
// Throws std::invalid_argument for an unknown level.
void init_process(const std::string& name, const ProcessOptions& options);

// init_process, then body(); an exception is logged as the reason the process stops. Returns the
// exit code: body's, or 1 after an exception.
int run_main(const std::string& name, const ProcessOptions& options, const std::function<int()>& body);

// The exit code of a process cut off from the swarm: a dg-agent (planner::AgentHost::unheard_by_ground,
// deaf; util::PeerWatch), a dg-guidance (util::PeerWatch), a dg-sim (sim::CutOff), a dg-ctl that no
// reader acknowledged. Started again, a new participant pairs up afresh (systemd's
// Restart=on-failure, dg-launch).
inline constexpr int kExitUnheard = 3;

// False once SIGINT or SIGTERM arrived (or request_stop() was called).
bool running();
void request_stop();
// Sleeps up to `d`, returning early (false) when a stop was requested.
bool sleep_while_running(std::chrono::nanoseconds d);

// Runs a command (args[0] found on PATH unless it has a slash) to its end, with stdout, and stderr
// unless `keep_stderr`, sent to /dev/null and none of our other descriptors. Its exit code, or -1 when
// it could not start or died of a signal.
int run_command(std::vector<std::string> args, bool keep_stderr = false);
// The same with stdout and stderr written to the file `log` (truncated).
int run_command_logged(std::vector<std::string> args, const std::string& log);

}  // namespace dg::util
