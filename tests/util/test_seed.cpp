// `--seeds A-B` as dg-bench reads it (util::parse_seed_range): whole ranges and single seeds are
// taken exactly, everything else is refused with the reason, before a mission flies.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "limits/limits.hpp"
#include "util/seed.hpp"

namespace dg::util {
namespace {

void expect_range(const std::string& text, std::uint64_t first, std::uint64_t last) {
  const SeedRange seeds = parse_seed_range(text);
  EXPECT_EQ(seeds.first, first) << text;
  EXPECT_EQ(seeds.last, last) << text;
  EXPECT_EQ(seeds.count(), last - first + 1) << text;
}

// The reason parse_seed_range gives for `text`, or "" when it takes it.
std::string refusal(const std::string& text) {
  try {
    parse_seed_range(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SeedRange, RangesAndSingleSeedsAreTakenExactly) {
  expect_range("3-4", 3, 4);
  expect_range("1001-1030", 1001, 1030);
  expect_range("7", 7, 7);
  expect_range("0-0", 0, 0);
  expect_range("007-9", 7, 9);
  expect_range("18446744073709551615", UINT64_MAX, UINT64_MAX);  // the largest seed, one run
  expect_range("18446744073709541616-18446744073709551615", UINT64_MAX - 9999, UINT64_MAX);
  EXPECT_EQ(to_string(parse_seed_range("1001-1030")), "1001-1030");
  EXPECT_EQ(to_string(parse_seed_range("7-7")), "7");
}

TEST(SeedRange, MalformedBackwardsOrTooLongRangesAreRefusedWithTheReason) {
  for (const std::string text : {"", "-", "x", "3-", "-4", "+3", " 3", "3 ", "3-4-5", "3.5", "1e3", "3--4", "0x10"})
    EXPECT_EQ(refusal(text), "'" + text + "': expected N or A-B with A <= B, whole numbers");
  EXPECT_EQ(refusal("4-3"), "'4-3': the range ends before it starts");
  EXPECT_EQ(refusal("18446744073709551616"),
            "'18446744073709551616': 18446744073709551616 is above the largest seed, 18446744073709551615");
  EXPECT_EQ(refusal("1-" + std::to_string(limits::kMaxBenchRuns)), "");
  EXPECT_EQ(refusal("1-" + std::to_string(limits::kMaxBenchRuns + 1)),
            "'1-10001': 10001 seeds, more than the limit of 10000");
  EXPECT_EQ(refusal("0-18446744073709551615"),
            "'0-18446744073709551615': 1.84467440737096e+19 seeds, more than the limit of 10000");
}

}  // namespace
}  // namespace dg::util
