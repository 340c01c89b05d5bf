// Flags beyond the limits: the binary exits 2 with a message naming the flag, before it starts
// anything (the threads, the drones or the DDS participant the value would ask for).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

const std::string kDiamond = std::string(DG_SCENARIOS_DIR) + "/diamond4-leave.yaml";

struct Run {
  int code;
  std::string printed;
};

Run run(const std::string& binary, const std::string& args) {
  const std::string cmd = std::string(DG_BIN_DIR) + "/" + binary + " " + args + " 2>&1";
  Run r{-1, ""};
  FILE* out = popen(cmd.c_str(), "r");
  if (!out) return r;
  std::array<char, 256> buf;
  while (fgets(buf.data(), buf.size(), out)) r.printed += buf.data();
  const int status = pclose(out);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void expect_refused(const std::string& binary, const std::string& args, const std::string& flag) {
  const Run r = run(binary, args);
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

TEST(FaultyFlags, AnUnknownFlagExits2Everywhere) {
  expect_refused("dg-run", kDiamond + " --inproc --no-such-flag", "--no-such-flag");
  expect_refused("dg-paas-solve", "--shape square --n 4 --no-such-flag", "--no-such-flag");
}

}  // namespace
