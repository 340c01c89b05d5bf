// `dg-bench missions --seeds` and `dg-bench gap --seeds` as a user runs them: one mission per seed
// (missions: the run's noise seed; gap: the trial numbers), every run in the JSON with its seed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;

dg::test::CommandResult bench(const std::string& args) {
  return dg::test::run_command_line(std::string(DG_BENCH) + " " + args);
}

// A folder of this test's own, removed after it.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("dg-bench-seeds-" + std::to_string(getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

// diamond4-gap1.7 maps its wall from noisy scans, so each seed flies a little differently.
TEST(BenchSeeds, MissionsFliesEachScenarioOncePerSeed) {
  const Scratch scratch;
  const fs::path json = scratch.dir / "missions.json";
  const auto r =
      bench("missions --dir " DG_SCENARIOS_DIR " --scenarios diamond4-gap1.7 --seeds 3-4 --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.printed;
  EXPECT_NE(r.printed.find("each scenario flown once per seed 3-4"), std::string::npos) << r.printed;
  // The row: 2 runs, 2 successes, no collision.
  EXPECT_NE(r.printed.find("diamond4-gap1.7              2       2    0/0"), std::string::npos) << r.printed;
  const nlohmann::json runs = nlohmann::json::parse(std::ifstream(json));
  ASSERT_EQ(runs.size(), 2u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i]["scenario"], "diamond4-gap1.7");
    EXPECT_EQ(runs[i]["seed"], 3 + i);
    EXPECT_TRUE(runs[i]["success"]);
  }
  EXPECT_NE(runs[0]["min_obstacle_clearance"], runs[1]["min_obstacle_clearance"]) << "the seed reached the runner";
}

// A scenario that is not there is named, and the benchmark exits 2 instead of aborting.
TEST(BenchSeeds, AMissingScenarioIsNamedAndExits2) {
  const auto r = bench("missions --dir /nonexistent-dg --scenarios triangle3-join");
  EXPECT_EQ(r.code, 2) << r.printed;
  EXPECT_NE(r.printed.find("dg-bench missions: /nonexistent-dg/triangle3-join.yaml"), std::string::npos) << r.printed;
}

// Without --seeds a scenario flies once, on its own seed, in the per-run table.
TEST(BenchSeeds, MissionsWithoutSeedsFliesTheScenarioSeedOnce) {
  const Scratch scratch;
  const fs::path json = scratch.dir / "missions.json";
  const auto r = bench("missions --dir " DG_SCENARIOS_DIR " --scenarios triangle3-join --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.printed;
  EXPECT_NE(r.printed.find("recovery per event"), std::string::npos) << r.printed;
  const nlohmann::json runs = nlohmann::json::parse(std::ifstream(json));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["seed"], 1) << "triangle3-join.yaml's seed";
}

TEST(BenchSeeds, GapFliesTrialsAToB) {
  const Scratch scratch;
  const fs::path json = scratch.dir / "gap.json", out = scratch.dir / "runs";
  const auto r = bench("gap --widths 3.2 --methods vrb --seeds 7-8 --json " + json.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.printed;
  EXPECT_NE(r.printed.find("diamond4, 2 trials per cell (seeds 7-8)"), std::string::npos) << r.printed;
  const nlohmann::json cells = nlohmann::json::parse(std::ifstream(json));
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0]["trials"], 2);
  EXPECT_EQ(cells[0]["seeds"], nlohmann::json::array({7, 8}));
  EXPECT_TRUE(fs::is_directory(out / "vrb-diamond4-gap3.20-trial7"));
  EXPECT_TRUE(fs::is_directory(out / "vrb-diamond4-gap3.20-trial8"));
  EXPECT_FALSE(fs::exists(out / "vrb-diamond4-gap3.20-trial0"));
}

}  // namespace
