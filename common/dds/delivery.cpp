#include "dds/delivery.hpp"

#include <algorithm>

#include "util/percentile.hpp"

namespace dg::dds {

void Delivery::add(int sender, std::uint64_t seq, double latency_ms, double received_wall_s) {
  latencies_ms_.push_back(latency_ms);
  auto [it, first] = senders_.try_emplace(sender);
  Sender& s = it->second;
  ++s.received;
  if (first) {
    s.first_seq = s.last_seq = seq;
    s.last_wall_s = received_wall_s;
    return;
  }
  if (seq <= s.last_seq) return;  // a replay or a late one: its place was counted lost, now it came
  const double gap = received_wall_s - s.last_wall_s;
  longest_gap_s_ = std::max(longest_gap_s_, gap);
  if (gap > kStallSeconds) ++stalls_;
  s.last_seq = seq;
  s.last_wall_s = received_wall_s;
}

DeliveryStats Delivery::stats() const {
  DeliveryStats out;
  for (const auto& [id, s] : senders_) {
    const std::uint64_t span = s.last_seq - s.first_seq + 1;
    out.received += s.received;
    out.lost += span > s.received ? span - s.received : 0;
  }
  if (out.received + out.lost > 0)
    out.rate = static_cast<double>(out.received) / static_cast<double>(out.received + out.lost);
  if (!latencies_ms_.empty()) {
    std::vector<double> sorted = latencies_ms_;
    std::sort(sorted.begin(), sorted.end());
    out.latency_p50_ms = util::nearest_rank(sorted, 0.5);
    out.latency_p99_ms = util::nearest_rank(sorted, 0.99);
    out.latency_max_ms = sorted.back();
  }
  out.stalls = stalls_;
  out.longest_gap_s = longest_gap_s_;
  return out;
}

nlohmann::json to_json(const DeliveryStats& s) {
  return {{"received", s.received},
          {"lost", s.lost},
          {"delivery_rate", s.rate},
          {"latency_p50_ms", s.latency_p50_ms},
          {"latency_p99_ms", s.latency_p99_ms},
          {"latency_max_ms", s.latency_max_ms},
          {"stalls_over_1s", s.stalls},
          {"longest_gap_s", s.longest_gap_s}};
}

}  // namespace dg::dds
