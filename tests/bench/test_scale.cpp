// `dg-bench scale` as a user runs it, on a 300-drone mission and its 30-drone cousin: every drone
// flies and replans, none collides, and the swarm term's work per replan does not grow with the
// swarm (the spatial index's point; counts, not times, so the machine's load cannot move them).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;

TEST(BenchScale, ThreeHundredDronesFlyWithoutCollisionAndTheSwarmTermsWorkPerReplanStaysFlat) {
  const fs::path json = fs::temp_directory_path() / ("dg-bench-scale-test-" + std::to_string(getpid()) + ".json");
  const auto r = dg::test::run_command_line(std::string(DG_BENCH) + " scale --agents 30,300 --sim-seconds 3 --json " +
                                            json.string());
  ASSERT_EQ(r.code, 0) << r.printed;
  EXPECT_NE(r.printed.find("ms against drones, log-log"), std::string::npos) << r.printed;
  const nlohmann::json rows = nlohmann::json::parse(std::ifstream(json));
  fs::remove(json);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) {
    SCOPED_TRACE(row.dump());
    const int n = row["agents"];
    EXPECT_EQ(row["collisions"]["agent"], 0);
    EXPECT_EQ(row["collisions"]["obstacle"], 0);
    EXPECT_GE(row["min_agent_distance"].get<double>(), 0.4);
    // Every drone replans at its 5 Hz, the start's first cycle aside.
    EXPECT_GE(row["replans"].get<double>(), 4.0 * n * row["sim_s"].get<double>());
  }
  EXPECT_LE(rows[1]["swarm_evaluations_per_replan"].get<double>(),
            1.5 * rows[0]["swarm_evaluations_per_replan"].get<double>());
}

}  // namespace
