#pragma once
// The echo side as a child process (`dg-latency --echo`), so a ping crosses the DDS transport
// between two processes as it would between two services. Stopped by PID and reaped on
// destruction; it also dies with its parent (--parent-pid) if the pinger is killed outright.
#include <sys/types.h>

#include <string>
#include <vector>

namespace dg::latency {

class EchoPeer {
 public:
  // Spawns this executable with `args` (plus --parent-pid), behind `wrapper` when given (e.g.
  // `ip netns exec NS`, which execs in place, so the PID is still the echo's); throws
  // std::runtime_error on failure.
  explicit EchoPeer(std::vector<std::string> args, const std::vector<std::string>& wrapper = {});
  ~EchoPeer();
  EchoPeer(const EchoPeer&) = delete;
  EchoPeer& operator=(const EchoPeer&) = delete;

  pid_t pid() const { return pid_; }
  // Empty while it runs, else how it ended ("exit code 1", "signal 9"); reaps it.
  std::string exited();
  // SIGTERM, then SIGKILL if it has not exited within 3 s; always reaped.
  void stop();

 private:
  pid_t pid_ = -1;
};

}  // namespace dg::latency
