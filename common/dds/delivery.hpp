#pragma once
// How a topic's samples arrive at one reader (design.md §8's QoS evidence, docs/network.md): per
// sender, the header's seq says what was lost and its stamp how late the rest came.
//   delivery rate  received / (received + seq gaps), over each sender's seq span;
//   latency        receipt minus stamp, in wall ms (both on the one mission clock);
//   stalls         gaps of more than kStallSeconds of wall time between two samples of one sender.
// Samples older than a sender's newest (replays, reordering) count as received but move nothing.
#include <cstdint>
#include <map>
#include <vector>

#include <nlohmann/json.hpp>

namespace dg::dds {

struct DeliveryStats {
  std::uint64_t received = 0, lost = 0;
  double rate = 1.0;  // received / (received + lost); 1 with nothing received
  double latency_p50_ms = 0.0, latency_p99_ms = 0.0, latency_max_ms = 0.0;
  int stalls = 0;  // gaps > kStallSeconds
  double longest_gap_s = 0.0;
};

inline constexpr double kStallSeconds = 1.0;

class Delivery {
 public:
  // latency_ms: receipt minus stamp in wall ms; received_wall_s: the receipt's wall time in s.
  void add(int sender, std::uint64_t seq, double latency_ms, double received_wall_s);
  DeliveryStats stats() const;

 private:
  struct Sender {
    std::uint64_t first_seq = 0, last_seq = 0, received = 0;
    double last_wall_s = 0.0;
  };
  std::map<int, Sender> senders_;
  std::vector<double> latencies_ms_;
  int stalls_ = 0;
  double longest_gap_s_ = 0.0;
};

nlohmann::json to_json(const DeliveryStats& s);

}  // namespace dg::dds
