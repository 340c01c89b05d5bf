#pragma once
// A service started by a test: spawned with the test's environment (so the same DG_DOMAIN and
// DG_PROFILE), stopped by its PID with SIGTERM, and required to exit 0 — a clean shutdown is part
// of what every service test checks.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <string>
#include <vector>

extern char** environ;

namespace dg::test {

// A domain of the test's own (ctest runs DDS tests side by side), on loopback only.
inline void private_domain(int salt) {
  setenv("DG_DOMAIN", std::to_string(100 + (getpid() + salt) % 120).c_str(), 1);
  setenv("DG_PROFILE", "local", 1);
}

class Child {
 public:
  Child(const std::string& binary, std::vector<std::string> args) {
    const std::string exe = std::string(DG_BIN_DIR) + "/" + binary;
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Child() { stop(); }
  bool started() const { return pid_ > 0; }
  // SIGTERM and wait; true if it exited with status 0.
  bool stop() {
    if (pid_ <= 0) return clean_;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    clean_ = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    return clean_;
  }

 private:
  pid_t pid_ = -1;
  bool clean_ = false;
};

}  // namespace dg::test
