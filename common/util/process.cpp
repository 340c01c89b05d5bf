#include "util/process.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <stdexcept>
#include <thread>

namespace dg::util {

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

void add_process_options(CLI::App& app, ProcessOptions& options) {
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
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

}  // namespace dg::util
