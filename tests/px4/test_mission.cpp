// A mission through --px4 (docs/px4.md): dg-launch flies diamond4-gap1.7 with each drone's plan
// going through its dg-px4 to the emulated PX4 of its dg-sim, and drone 3's agent killed mid-flight.
// The swarm passes the gap with no collision; every PX4 was taken into offboard without a refusal
// and its heartbeat never paused for half a second; drone 3 holds within half a second of its
// agent's death, and leaves the swarm.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "support/launch_run.hpp"
#include "support/shm_cleanup.hpp"

using namespace dg;
using namespace std::chrono_literals;
using test::slurp;

TEST(Px4Mission, Diamond4ThroughDgPx4AndTheEmulatedPx4sWithAnAgentKilled) {
  test::private_domain(172);
  const test::ShmCleanup cleanup;
  test::RunDir dir("px4");
  test::Child launch("dg-launch",
                     {std::string(DG_SCENARIOS) + "/diamond4-gap1.7.yaml", "--px4", "--fault", "kill:dg-agent-3@4.5",
                      "--out", dir.path.string()},
                     dir.log());
  const auto [metrics, log] = test::finished_mission(launch, dir, 90s);
  ASSERT_TRUE(metrics.is_object());
  ASSERT_EQ(metrics["recovery"].size(), 1u) << metrics.dump();
  EXPECT_EQ(metrics["recovery"][0]["kind"], "leave");
  EXPECT_EQ(metrics["recovery"][0]["n_after"], 3);
  for (int id = 0; id < 4; ++id) {
    const std::string sim = slurp(dir.path / "logs" / ("dg-sim-" + std::to_string(id) + ".log"));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(sim, m,
                                  std::regex("largest gap in offboard ([0-9.]+) s\\) and flew (\\d+) setpoints "
                                             "\\(intervals p50 ([0-9.]+), p99 ([0-9.]+)[^;]*; (\\d+) failsafes, (\\d+) "
                                             "commands refused")))
        << sim;
    EXPECT_LT(std::stod(m[1]), 0.5) << "drone " << id;
    EXPECT_GT(std::stol(m[2]), 100) << "drone " << id;
    EXPECT_EQ(m[5], "0") << "drone " << id;
    EXPECT_EQ(m[6], "0") << "drone " << id << ": the bridge asked only what PX4's rules allowed";
    std::printf("drone %d: heartbeat gap %s s, setpoint intervals p50 %s p99 %s ms\n", id, m[1].str().c_str(),
                m[3].str().c_str(), m[4].str().c_str());
  }
  const auto killed = test::logged_at(log, "fault: killed dg-agent-3");
  const std::string bridge = slurp(dir.path / "logs" / "dg-px4-3.log");
  ASSERT_TRUE(killed) << log;
  // The first hold after the kill: a start on loaded cores can hold before the first plan.
  const auto held = test::logged_at(bridge, "drone 3: holds (no fresh plan)", *killed);
  ASSERT_TRUE(held) << log << bridge;
  std::printf("drone 3 held %.3f s after its agent was killed\n", *held - *killed);
  EXPECT_LT(*held - *killed, 0.5);
}
