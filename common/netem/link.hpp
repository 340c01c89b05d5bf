#pragma once
// One direction of an emulated link (design.md §8): what happens to each packet a host sends — dropped,
// or released after serialization at the link rate plus a one-way delay with jitter. Pure
// scheduling, no kernel: services/netem feeds it the packets of an NFQUEUE and issues the verdicts.
//
// Order policy: a link never reorders. A packet is released no earlier than the one before it, so a
// draw that would overtake its predecessor waits for it (netem reorders instead). DDS repairs or drops
// out-of-order fragments; keeping order spares it that, and a cellular bearer delivers in order too.
//
// Jitter varies from burst to burst, not within one: a packet offered less than kBurstGapNs after
// the previous one shares its delay, as packets queued together on a radio bearer are scheduled
// together. With a draw per packet (netem's way) a message of n packets arrived with the largest of
// n draws: a 5000-point cloud (3 samples, dozens of packets) took +24 % of 5g-good's 10 ms.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <string>

namespace dg::netem {

struct LinkProfile {
  std::string name;
  double delay_ms = 0;   // mean one-way delay
  double jitter_ms = 0;  // each packet's delay is uniform in [delay - jitter, delay + jitter], as netem's
  double loss = 0;       // probability that a packet is dropped, in [0, 1]
  double rate_mbit = 0;  // serialization rate, Mbit/s; 0: unlimited
};

// The design.md §8 profiles and `none` (no emulation); nullopt for any other name.
std::optional<LinkProfile> find_profile(const std::string& name);
inline constexpr const char* kProfileNames = "none, 5g-good, 5g-busy, degraded";
// Empty when usable, else which field is wrong and why.
std::string check(const LinkProfile& p);
// "10 ± 3 ms, 0.1 % loss, 50 Mbit/s"
std::string describe(const LinkProfile& p);

// One 5G NR slot at 15 kHz subcarrier spacing.
inline constexpr std::int64_t kBurstGapNs = 1'000'000;

class Link {
 public:
  // The same profile, seed and packets give the same verdicts.
  Link(LinkProfile profile, std::uint64_t seed);

  struct Verdict {
    bool drop = false;
    std::int64_t release_ns = 0;  // when to let the packet go (same clock as now_ns)
  };
  // A packet of `bytes` (whole IP packet) offered at `now_ns`; calls come in time order.
  Verdict offer(std::int64_t now_ns, std::size_t bytes);

  const LinkProfile& profile() const { return profile_; }

 private:
  double uniform();  // [0, 1), the same on every standard library

  LinkProfile profile_;
  std::mt19937_64 rng_;
  std::int64_t link_free_ns_;  // when the previous packet has been serialized
  std::int64_t last_release_ns_;
  std::int64_t last_offer_ns_;  // when the previous packet (lost or not) was offered
  double burst_delay_ms_ = 0;   // the delay of the current burst
};

}  // namespace dg::netem
