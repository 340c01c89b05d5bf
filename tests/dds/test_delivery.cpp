// The delivery meter behind docs/network.md's QoS table: losses from seq gaps, stalls from arrival
// gaps, latency percentiles.
#include <gtest/gtest.h>

#include "dds/delivery.hpp"

namespace dg::dds {
namespace {

TEST(Delivery, CountsSeqGapsAsLostPerSender) {
  Delivery d;
  // Sender 1: seq 1..10 without 4 and 7; sender 2: seq 5..9 complete (a late joiner starts anywhere).
  for (std::uint64_t seq = 1; seq <= 10; ++seq)
    if (seq != 4 && seq != 7) d.add(1, seq, 2.0, 0.1 * static_cast<double>(seq));
  for (std::uint64_t seq = 5; seq <= 9; ++seq) d.add(2, seq, 2.0, 0.1 * static_cast<double>(seq));
  const DeliveryStats s = d.stats();
  EXPECT_EQ(s.received, 13u);
  EXPECT_EQ(s.lost, 2u);
  EXPECT_DOUBLE_EQ(s.rate, 13.0 / 15.0);
  EXPECT_EQ(s.stalls, 0);
}

TEST(Delivery, AStallIsAGapOfMoreThanASecondBetweenOneSendersSamples) {
  Delivery d;
  d.add(1, 1, 1.0, 0.0);
  d.add(2, 1, 1.0, 0.5);  // another sender's samples do not fill sender 1's gap
  d.add(2, 2, 1.0, 1.0);
  d.add(1, 2, 1.0, 1.6);  // 1.6 s after its last: one stall
  d.add(1, 3, 1.0, 2.5);  // 0.9 s: none
  d.add(1, 1, 1.0, 2.6);  // a replay: received, moves nothing
  const DeliveryStats s = d.stats();
  EXPECT_EQ(s.stalls, 1);
  EXPECT_DOUBLE_EQ(s.longest_gap_s, 1.6);
  EXPECT_EQ(s.received, 6u);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_DOUBLE_EQ(s.rate, 1.0);
}

TEST(Delivery, LatencyPercentilesAreMeasuredValues) {
  Delivery d;
  for (int i = 1; i <= 100; ++i) d.add(0, static_cast<std::uint64_t>(i), static_cast<double>(i), 0.01 * i);
  const DeliveryStats s = d.stats();
  EXPECT_DOUBLE_EQ(s.latency_p50_ms, 50.0);
  EXPECT_DOUBLE_EQ(s.latency_p99_ms, 99.0);
  EXPECT_DOUBLE_EQ(s.latency_max_ms, 100.0);
  EXPECT_EQ(to_json(s)["stalls_over_1s"], 0);
}

}  // namespace
}  // namespace dg::dds
