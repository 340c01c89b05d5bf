#include "latency/peer.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace dg::latency {

namespace {
std::string describe(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}
}  // namespace

EchoPeer::EchoPeer(std::vector<std::string> args, const std::vector<std::string>& wrapper) {
  // /proc/self/exe, not argv[0]: the pinger may have been started through PATH or a relative path.
  const std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
  args.insert(args.begin(), exe);
  args.insert(args.begin(), wrapper.begin(), wrapper.end());
  args.push_back("--parent-pid");
  args.push_back(std::to_string(getpid()));
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child inherits the environment, hence DG_DOMAIN, DG_PROFILE and DG_QOS_DIR, but none of
  // our descriptors: it would otherwise hold the pinger's DDS sockets open as long as it runs.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  const int err = posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) {
    pid_ = -1;
    throw std::runtime_error(std::string("cannot start the echo peer ") + argv[0] + ": " + std::strerror(err));
  }
}

EchoPeer::~EchoPeer() { stop(); }

std::string EchoPeer::exited() {
  if (pid_ <= 0) return "stopped";
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) != pid_) return "";
  pid_ = -1;
  return describe(status);
}

void EchoPeer::stop() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  int status = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (waitpid(pid_, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      kill(pid_, SIGKILL);  // a participant that hangs in teardown must not outlive the measurement
      waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pid_ = -1;
}

}  // namespace dg::latency
