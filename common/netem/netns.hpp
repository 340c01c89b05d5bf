#pragma once
// A topology of deploy/netem/dg-netns for the length of a run: a ground station `gs` and drones
// `d1`..`dN` as network namespaces of our own on one bridge, the link profile emulated on every
// host's interface. Processes run in a host through exec_in(host) (`ip netns exec` execs, so the
// PID a supervisor holds is the process's own); enter(host) moves this process itself there.
// Destroyed (also on an exception or a stop), it steps back into the original namespace and removes
// everything, stopping whatever still runs inside; a process killed outright leaves it to
// `dg-netns clean`, which the next topology's `up` runs first.
#include <string>
#include <vector>

namespace dg::netem {

class Netns {
 public:
  // Prefix: `stem` and this process's pid. The emulators log to log_dir/dg-netem-HOST.log (an
  // existing directory; empty: with the topology, gone once it is). Throws std::runtime_error if the
  // topology cannot be brought up (not root, no iptables, …).
  Netns(const std::string& stem, const std::string& profile, int drones, const std::string& log_dir = "");
  ~Netns();
  Netns(const Netns&) = delete;
  Netns& operator=(const Netns&) = delete;

  const std::string& prefix() const { return prefix_; }
  // The command prefix that runs a command in host `host` (gs, d1, …).
  std::vector<std::string> exec_in(const std::string& host) const;
  // This process into host's namespace (its DDS participants then have only that host's interface).
  // Throws std::runtime_error.
  void enter(const std::string& host);
  // The ground station's address on the bridge (a discovery server listens there).
  static constexpr const char* kGroundStation = "10.213.0.1";

 private:
  void leave();  // back to the original namespace, then `dg-netns down`

  std::string script_, prefix_;
  int original_ns_ = -1;  // this process's network namespace before enter()
};

}  // namespace dg::netem
