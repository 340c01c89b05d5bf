#pragma once
// The two roles of dg-latency. The pinger publishes a cloud on dg/latency/ping and waits for the
// echo to return it on dg/latency/pong; one-way latency is half the round trip on the pinger's
// steady clock, so the two hosts need no clock synchronisation.
#include <optional>
#include <string>
#include <vector>

#include "latency/stats.hpp"

namespace dg::latency {

struct PingOptions {
  // Cloud sizes, each in [1, kMaxPoints]. A cloud above msg::MAX_CLOUD_POINTS travels as several
  // PointCloud samples of at most that many points, and its latency is that of its last part.
  std::vector<int> points;
  int samples = 20;        // measured round trips per size
  int warmup = 3;          // round trips per size before those, not counted
  double timeout_s = 2.0;  // a pong later than this is a lost sample
  double discovery_s = 15.0;
  bool default_qos = false;               // Fast DDS default endpoint QoS instead of the topic table's
  bool spawn_echo = true;                 // false: an echo already runs elsewhere on the domain (another host)
  std::vector<std::string> echo_wrapper;  // the echo's command prefix, e.g. `ip netns exec NS`
  std::string log_level = "info";
};

// Parts of one cloud at most: agent ids 0..9 key them, so no part replaces another in a keep-last-1 history.
inline constexpr int kMaxParts = 10;
int max_points();  // kMaxParts * msg::MAX_CLOUD_POINTS

struct PingResult {
  std::vector<Row> rows;  // one per size, in the order given
  std::string profile;    // the QoS profile the participants used
};

// nullopt when a stop was requested before the end. Throws std::runtime_error when the echo is not
// found or dies.
std::optional<PingResult> ping(const PingOptions& options);

// Returns every ping as a pong until a stop is requested (or the parent, when given, is gone).
int echo(bool default_qos, int parent_pid);

}  // namespace dg::latency
