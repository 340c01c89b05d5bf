#include "util/process.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdio>
#include <cerrno>
#include <csignal>
#include <stdexcept>
#include <thread>

#include "limits/limits.hpp"

extern char** environ;

namespace dg::util {

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

void add_process_options(CLI::App& app, ProcessOptions& options) {
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

void add_params_option(CLI::App& app, std::string& file) {
  app.add_option("--params", file, "parameter file whose keys override the shipped defaults (docs/design.md §6.4)");
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

void add_drone_options(CLI::App& app, std::vector<int>& ids, const std::string& what) {
  auto* one = app.add_option_function<int>(
                     "--id", [&ids](int id) { ids = {id}; }, "the drone this process " + what)
                  ->check(CLI::Range(0, limits::kMaxAgentId));
  auto* many = app.add_option_function<std::string>(
      "--ids",
      [&ids](const std::string& range) {
        int a = 0, b = -1;
        char end = 0;
        if (std::sscanf(range.c_str(), "%d-%d%c", &a, &b, &end) != 2 || a < 0 || b < a || b > limits::kMaxAgentId)
          throw CLI::ValidationError(
              "--ids", "'" + range + "': expected A-B with 0 <= A <= B <= " + std::to_string(limits::kMaxAgentId));
        if (b - a + 1 > limits::kMaxAgents)
          throw CLI::ValidationError("--ids",
                                     "'" + range + "': " + limits::too_many(b - a + 1, limits::kMaxAgents, "drones"));
        ids.clear();
        for (int i = a; i <= b; ++i) ids.push_back(i);
      },
      "A-B: the drones A..B this process " + what);
  one->excludes(many);
  many->excludes(one);
}

CLI::Option* add_seeds_option(CLI::App& app, std::optional<SeedRange>& seeds, const std::string& what) {
  return app.add_option_function<std::string>(
      "--seeds",
      [&seeds](const std::string& text) {
        try {
          seeds = parse_seed_range(text);
        } catch (const std::invalid_argument& e) {
          throw CLI::ValidationError("--seeds", e.what());
        }
      },
      "A-B or N: " + what);
}

void init_process(const std::string& name, const ProcessOptions& options) {
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  const auto level = spdlog::level::from_str(options.log_level);
  if (level == spdlog::level::off && options.log_level != "off")
    throw std::invalid_argument("unknown log level '" + options.log_level + "'");
  logger->set_level(level);
  spdlog::set_default_logger(logger);

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int run_main(const std::string& name, const ProcessOptions& options, const std::function<int()>& body) {
  try {
    init_process(name, options);
    const int code = body();
    spdlog::info("stopped (exit code {})", code);
    return code;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

bool running() { return !g_stop.load(); }
void request_stop() { g_stop.store(true); }

bool sleep_while_running(std::chrono::nanoseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  while (running()) {
    const auto left = end - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return true;
    std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(left, std::chrono::milliseconds(20)));
  }
  return false;
}

namespace {

// stdout to `out`; stderr there too when `err_too`.
int spawn_and_wait(std::vector<std::string> args, const char* out, bool err_too) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (err_too) posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addclosefrom_np(&fa, 3);
  pid_t pid = -1;
  const int err = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int run_command(std::vector<std::string> args, bool keep_stderr) {
  return spawn_and_wait(std::move(args), "/dev/null", !keep_stderr);
}

int run_command_logged(std::vector<std::string> args, const std::string& log) {
  return spawn_and_wait(std::move(args), log.c_str(), true);
}

}  // namespace dg::util
