#pragma once
// A service started by a test: spawned with the test's environment (so the same DG_DOMAIN and
// DG_PROFILE), stopped by its PID with SIGTERM, and required to exit 0 — a clean shutdown is part
// of what every service test checks.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace dg::test {

// A domain of the test's own (ctest runs DDS tests side by side), on loopback only: of 100..219,
// the first from (pid + salt) whose lock file this process can take. The lock is held until the
// process exits (the descriptor stays open), so two tests side by side never share a domain; a
// domain from the pid alone did, now and then, and one test then heard the other's DVS.
inline void private_domain(int salt) {
  int domain = 100 + (getpid() + salt) % 120;
  for (int i = 0; i < 120; ++i) {
    const int d = 100 + (getpid() + salt + i) % 120;
    const std::string lock = "/tmp/dg-test-domain-" + std::to_string(d) + ".lock";
    const int fd = open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0) {
      domain = d;
      break;
    }
    if (fd >= 0) close(fd);
  }
  setenv("DG_DOMAIN", std::to_string(domain).c_str(), 1);
  setenv("DG_PROFILE", "local", 1);
}

class Child {
 public:
  // log: a file for the child's stdout and stderr; empty: the test's own.
  Child(const std::string& binary, std::vector<std::string> args, const std::string& log = "") {
    const std::string exe = std::string(DG_BIN_DIR) + "/" + binary;
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    if (!log.empty()) {
      posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&fa, 1, 2);
    }
    if (posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() { stop(); }
  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  void signal(int sig) const {
    if (pid_ > 0) kill(pid_, sig);
  }
  // SIGTERM and wait; true if it exited with status 0.
  bool stop() {
    if (pid_ <= 0) return clean_;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    ended(status);
    return clean_;
  }
  // The exit code (-1 after a signal) if it ends within `timeout`, else nothing (still running).
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return code_;
    const auto end = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ended(status);
    return code_;
  }

 private:
  void ended(int status) {
    pid_ = -1;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    clean_ = code_ == 0;
  }

  pid_t pid_ = -1;
  int code_ = -1;
  bool clean_ = false;
};

}  // namespace dg::test
