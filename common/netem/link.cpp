#include "netem/link.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace dg::netem {

std::optional<LinkProfile> find_profile(const std::string& name) {
  if (name == "none") return LinkProfile{"none", 0, 0, 0, 0};
  if (name == "5g-good") return LinkProfile{"5g-good", 10, 3, 0.001, 0};
  if (name == "5g-busy") return LinkProfile{"5g-busy", 25, 10, 0.01, 50};
  if (name == "degraded") return LinkProfile{"degraded", 80, 30, 0.05, 0};
  return std::nullopt;
}

std::string check(const LinkProfile& p) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(p.delay_ms) || p.delay_ms < 0) return "delay must be >= 0 ms";
  if (!finite(p.jitter_ms) || p.jitter_ms < 0) return "jitter must be >= 0 ms";
  if (p.jitter_ms > p.delay_ms) return "jitter must not exceed the delay (a packet cannot leave before it was sent)";
  if (!finite(p.loss) || p.loss < 0 || p.loss > 1) return "loss must be a probability in [0, 1]";
  if (!finite(p.rate_mbit) || p.rate_mbit < 0) return "rate must be >= 0 Mbit/s (0: unlimited)";
  return "";
}

std::string describe(const LinkProfile& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%g ± %g ms one way, %g %% loss", p.delay_ms, p.jitter_ms, p.loss * 100);
  std::string out = buf;
  if (p.rate_mbit > 0) {
    std::snprintf(buf, sizeof buf, ", %g Mbit/s", p.rate_mbit);
    out += buf;
  }
  return out;
}

Link::Link(LinkProfile profile, std::uint64_t seed)
    : profile_(std::move(profile)),
      rng_(seed),
      link_free_ns_(std::numeric_limits<std::int64_t>::min()),
      last_release_ns_(std::numeric_limits<std::int64_t>::min()),
      last_offer_ns_(std::numeric_limits<std::int64_t>::min()) {}

double Link::uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

Link::Verdict Link::offer(std::int64_t now_ns, std::size_t bytes) {
  // Both draws always happen, so a packet's fate does not shift the stream of those after it.
  const bool lost = uniform() < profile_.loss;
  const double draw_ms = profile_.delay_ms + profile_.jitter_ms * (2 * uniform() - 1);
  if (last_offer_ns_ == std::numeric_limits<std::int64_t>::min() || now_ns - last_offer_ns_ >= kBurstGapNs)
    burst_delay_ms_ = draw_ms;
  last_offer_ns_ = now_ns;
  const double delay_ms = burst_delay_ms_;
  // A lost packet never occupies the link, as with netem (it drops before queueing).
  if (lost) return {true, now_ns};
  std::int64_t sent = now_ns;
  if (profile_.rate_mbit > 0) {
    // Serialization: the link carries one packet at a time, at rate bits per second.
    const auto tx_ns = static_cast<std::int64_t>(std::llround(static_cast<double>(bytes) * 8e3 / profile_.rate_mbit));
    sent = std::max(now_ns, link_free_ns_) + tx_ns;
    link_free_ns_ = sent;
  }
  const std::int64_t release =
      std::max(sent + static_cast<std::int64_t>(std::llround(delay_ms * 1e6)), last_release_ns_);
  last_release_ns_ = release;
  return {false, release};
}

}  // namespace dg::netem
