// Flags beyond the limits: the binary exits 2 with a message naming the flag, before it starts
// anything (the threads, the drones or the DDS participant the value would ask for).
#include <gtest/gtest.h>

#include <string>

#include "support/command.hpp"

namespace {

const std::string kDiamond = std::string(DG_SCENARIOS_DIR) + "/diamond4-leave.yaml";

void expect_refused(const std::string& binary, const std::string& args, const std::string& flag) {
  const auto r = dg::test::run_command_line(std::string(DG_BIN_DIR) + "/" + binary + " " + args);
  EXPECT_EQ(r.code, 2) << binary << " " << args << ": " << r.printed;
  EXPECT_NE(r.printed.find(flag), std::string::npos) << binary << " " << args << ": " << r.printed;
}

TEST(FaultyFlags, DgRunRefuses100000Threads) {
  expect_refused("dg-run", kDiamond + " --inproc --threads 100000", "--threads: Value 100000 not in range 0 to 256");
}

TEST(FaultyFlags, DroneIdsBeyondTheLimitsAreRefused) {
  expect_refused("dg-agent", "--id 4096", "--id: Value 4096 not in range 0 to 4095");
  expect_refused("dg-agent", "--ids 0-5000", "--ids: '0-5000'");
  expect_refused("dg-agent", "--ids 0-2000", "--ids: '0-2000': 2001 drones, more than the limit of 1024");
  expect_refused("dg-ctl", "join --id 5000 --at 0,0,1", "--id: Value 5000 not in range 0 to 4095");
}

TEST(FaultyFlags, PositionsSpeedsAndCountsBeyondTheLimitsAreRefused) {
  expect_refused("dg-ctl", "join --id 7 --at 1e300,0,1.5", "--at: Value 1e300 not in range");
  expect_refused("dg-ctl", "goal 0,1e300,1.5", "position: Value 1e300 not in range");
  expect_refused("dg-ctl", "goal 0,0,1.5 --v-max 1000", "--v-max: Value 1000 not in range");
  expect_refused("dg-paas-solve", "--shape square --n 100000", "--n: Value 100000 not in range 1 to 1024");
}

TEST(FaultyFlags, Ros2MirrorRatesAndPathsOutOfRangeAreRefused) {
  expect_refused("dg-ros2", "--rate 0", "--rate: Value 0 not in range");
  expect_refused("dg-ros2", "--path-poses 1", "--path-poses: Value 1 not in range 2 to 10000");
}

TEST(FaultyFlags, BadSeedRangesAreRefusedBeforeAnyMissionFlies) {
  expect_refused("dg-bench", "missions --seeds 4-3", "--seeds: '4-3': the range ends before it starts");
  expect_refused("dg-bench", "missions --seeds 1-", "--seeds: '1-': expected N or A-B with A <= B");
  expect_refused("dg-bench", "gap --seeds 1-20000", "--seeds: '1-20000': 20000 seeds, more than the limit of 10000");
  expect_refused("dg-bench", "gap --seeds 1-2 --trials 3", "--trials excludes --seeds");
  expect_refused("dg-bench", "gap --trials 20000", "--trials: Value 20000 not in range 1 to 10000");
}

TEST(FaultyFlags, AnUnknownFlagExits2Everywhere) {
  expect_refused("dg-run", kDiamond + " --inproc --no-such-flag", "--no-such-flag");
  expect_refused("dg-paas-solve", "--shape square --n 4 --no-such-flag", "--no-such-flag");
}

}  // namespace
