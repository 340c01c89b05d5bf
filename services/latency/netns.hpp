#pragma once
// dg-latency --link: a topology of deploy/netem/dg-netns (ground station `gs` and drone `d1`, the
// link emulated in both directions) for the length of a measurement. While it exists this process
// is inside gs's network namespace, so the pinger's DDS participant has only gs's interfaces; the
// echo is started inside d1's. Destroyed (also on an exception or a stop), it steps back into the
// original namespace and removes everything; a process killed outright leaves it to `dg-netns
// clean`, which the next topology's `up` runs first.
#include <string>
#include <vector>

namespace dg::latency {

class Netns {
 public:
  // Throws std::runtime_error if the topology cannot be brought up (not root, no iptables, …).
  explicit Netns(const std::string& profile);
  ~Netns();
  Netns(const Netns&) = delete;
  Netns& operator=(const Netns&) = delete;

  const std::string& prefix() const { return prefix_; }
  // The command prefix that runs a command in host `host` (gs, d1).
  std::vector<std::string> exec_in(const std::string& host) const;

 private:
  void leave();  // back to the original namespace, then `dg-netns down`

  std::string script_, prefix_;
  int original_ns_ = -1;  // this process's network namespace before it entered gs
};

}  // namespace dg::latency
