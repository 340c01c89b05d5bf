// The link model dg-netem schedules with (common/netem): the delay, loss and rate a profile
// configures are the ones packets get, order is kept, and a seed reproduces a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "netem/link.hpp"

using namespace dg::netem;

namespace {

constexpr std::int64_t kMs = 1'000'000;

LinkProfile custom(double delay, double jitter, double loss, double rate) {
  return {"custom", delay, jitter, loss, rate};
}

// Delays (ms) of n packets 100 ms apart: far enough that order never holds one back.
std::vector<double> spaced_delays(Link& link, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    const std::int64_t now = i * 100 * kMs;
    const auto v = link.offer(now, 100);
    if (!v.drop) out.push_back(static_cast<double>(v.release_ns - now) / kMs);
  }
  return out;
}

}  // namespace

TEST(NetemLink, ProfilesAreThoseOfTheDesign) {
  const auto good = find_profile("5g-good"), busy = find_profile("5g-busy"), bad = find_profile("degraded");
  ASSERT_TRUE(good && busy && bad);
  EXPECT_EQ(good->delay_ms, 10);
  EXPECT_EQ(good->jitter_ms, 3);
  EXPECT_DOUBLE_EQ(good->loss, 0.001);
  EXPECT_EQ(good->rate_mbit, 0);
  EXPECT_EQ(busy->delay_ms, 25);
  EXPECT_EQ(busy->jitter_ms, 10);
  EXPECT_DOUBLE_EQ(busy->loss, 0.01);
  EXPECT_EQ(busy->rate_mbit, 50);
  EXPECT_EQ(bad->delay_ms, 80);
  EXPECT_EQ(bad->jitter_ms, 30);
  EXPECT_DOUBLE_EQ(bad->loss, 0.05);
  EXPECT_EQ(find_profile("none")->delay_ms, 0);
  EXPECT_FALSE(find_profile("5g"));
  for (const auto* p : {&*good, &*busy, &*bad}) EXPECT_EQ(check(*p), "") << p->name;
}

TEST(NetemLink, BadParametersAreNamed) {
  EXPECT_NE(check(custom(-1, 0, 0, 0)).find("delay"), std::string::npos);
  EXPECT_NE(check(custom(10, 11, 0, 0)).find("jitter"), std::string::npos);
  EXPECT_NE(check(custom(10, 1, 1.5, 0)).find("loss"), std::string::npos);
  EXPECT_NE(check(custom(10, 1, 0, -3)).find("rate"), std::string::npos);
}

TEST(NetemLink, DelayIsUniformOverTheJitterBandAroundTheConfiguredDelay) {
  Link link(*find_profile("5g-good"), 7);
  const auto d = spaced_delays(link, 20000);
  double sum = 0;
  int low = 0;
  for (double v : d) {
    sum += v;
    low += v < 10;
  }
  const auto [mn, mx] = std::minmax_element(d.begin(), d.end());
  EXPECT_GE(*mn, 7.0);
  EXPECT_LE(*mx, 13.0);
  EXPECT_LT(*mn, 7.05);  // the whole band is used, not just its middle
  EXPECT_GT(*mx, 12.95);
  EXPECT_NEAR(sum / static_cast<double>(d.size()), 10.0, 0.05);  // standard error 0.012 ms
  EXPECT_NEAR(static_cast<double>(low) / static_cast<double>(d.size()), 0.5, 0.02);
}

TEST(NetemLink, LossRateIsTheConfiguredOne) {
  for (const char* name : {"5g-busy", "degraded"}) {
    const auto p = *find_profile(name);
    Link link(p, 3);
    const int n = 200000;
    int dropped = 0;
    for (int i = 0; i < n; ++i) dropped += link.offer(i * kMs, 100).drop;
    EXPECT_NEAR(static_cast<double>(dropped) / n, p.loss, 0.002) << name;  // > 4 standard errors
  }
  Link none(*find_profile("none"), 3);
  for (int i = 0; i < 10000; ++i) EXPECT_FALSE(none.offer(i * kMs, 100).drop);
}

TEST(NetemLink, RateSerializesPacketsOneAfterTheOther) {
  Link link(custom(5, 0, 0, 50), 1);
  // 1000 packets of 1250 B at once: 10 Mbit leave a 50 Mbit/s link in 0.2 s, 200 µs apart.
  std::int64_t last = 0;
  for (int i = 1; i <= 1000; ++i) {
    const auto v = link.offer(0, 1250);
    EXPECT_EQ(v.release_ns, 5 * kMs + i * 200'000) << i;
    last = v.release_ns;
  }
  EXPECT_EQ(last, 205 * kMs);
  // An idle link serializes a new packet at once, not after the backlog of the past.
  EXPECT_EQ(link.offer(1000 * kMs, 1250).release_ns, 1005 * kMs + 200'000);
}

TEST(NetemLink, JitterNeverReordersPackets) {
  Link link(custom(80, 30, 0, 0), 11);
  std::int64_t previous = 0;
  int held_back = 0;
  for (int i = 0; i < 5000; ++i) {
    // Bursts of 5 packets 0.1 ms apart, a burst every 1.5 ms: far closer than the 60 ms band.
    const std::int64_t now = (i / 5) * 3 * kMs / 2 + (i % 5) * kMs / 10;
    const auto v = link.offer(now, 100);
    ASSERT_GE(v.release_ns, previous) << "packet " << i << " overtook the one before it";
    ASSERT_GE(v.release_ns, now + 50 * kMs) << i;  // never earlier than the band allows
    held_back += v.release_ns == previous;
    previous = v.release_ns;
  }
  EXPECT_GT(held_back, 0);  // the policy did act: some draws waited for their predecessor
}

// A message's packets, sent back to back, see one delay: the cloud arrives after the configured
// delay plus serialization, not after the largest of its packets' draws.
TEST(NetemLink, PacketsOfOneBurstShareOneDelay) {
  Link link(custom(25, 10, 0, 50), 5);
  std::vector<double> burst_delays;
  for (int burst = 0; burst < 400; ++burst) {
    const std::int64_t start = burst * 100 * kMs;
    std::int64_t last = 0;
    for (int i = 0; i < 20; ++i) last = link.offer(start + i * 10'000, 1250).release_ns;  // 10 µs apart
    // 20 packets of 1250 B leave a 50 Mbit/s link 4 ms after the first was offered.
    burst_delays.push_back(static_cast<double>(last - start - 4 * kMs) / kMs);
  }
  const auto [mn, mx] = std::minmax_element(burst_delays.begin(), burst_delays.end());
  EXPECT_GT(*mn, 15.0);  // each burst within the band, spread over it
  EXPECT_LT(*mn, 16.0);
  EXPECT_LT(*mx, 35.0);
  EXPECT_GT(*mx, 34.0);
  std::sort(burst_delays.begin(), burst_delays.end());
  EXPECT_NEAR(burst_delays[burst_delays.size() / 2], 25.0, 1.0);  // a draw per packet: about 34 ms
}

TEST(NetemLink, TheSameSeedGivesTheSameVerdicts) {
  const auto p = *find_profile("degraded");
  Link a(p, 42), b(p, 42), c(p, 43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto va = a.offer(i * kMs, 500), vb = b.offer(i * kMs, 500), vc = c.offer(i * kMs, 500);
    ASSERT_EQ(va.drop, vb.drop) << i;
    ASSERT_EQ(va.release_ns, vb.release_ns) << i;
    differ += va.release_ns != vc.release_ns || va.drop != vc.drop;
  }
  EXPECT_GT(differ, 900);
}
