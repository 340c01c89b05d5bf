#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "params/params.hpp"
#include "runner/recording.hpp"
#include "scenario/scenario.hpp"
#include "util/yaml.hpp"

namespace {

namespace fs = std::filesystem;
using dg::params::Params;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("dg-params-" + std::to_string(::getpid()) + "-" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path file = path / name;
    std::ofstream(file) << text;
    return file.string();
  }
};

// The error load() gives for `text`, or "" if it loads.
std::string error_of(const TempDir& dir, const std::string& text) {
  try {
    dg::params::load(dg::params::defaults(), dir.write("p.yaml", text));
  } catch (const dg::util::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Params, TheShippedDefaultsLoadAndAreThoseTheDefaultFileSays) {
  const Params& p = dg::params::defaults();
  const dg::util::Yaml file = dg::util::Yaml::load_file(DG_SCENARIOS_DIR "/../params/default.yaml");
  EXPECT_EQ(p.agent.planner.swarm_margin, file["agent"]["planner"]["swarm_margin"].as<double>());
  EXPECT_EQ(p.guidance.search.yaw_deg, file["guidance"]["search"]["yaw_deg"].as<std::vector<double>>());
  EXPECT_EQ(p.host.max_pending_scans, file["agent"]["max_pending_scans"].as<int>());
  EXPECT_EQ(p.agent.map.size.z(), file["agent"]["local_map"]["size"].as<std::vector<double>>()[2]);
  EXPECT_GT(p.lidar.rays, 0);
}

TEST(Params, AnUnknownKeyIsAnErrorThatNamesTheFileAndTheKey) {
  const TempDir dir;
  const std::string e = error_of(dir, "agent:\n  planner:\n    swarm_margn: 0.3\n");
  EXPECT_NE(e.find(dir.path.string() + "/p.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("agent.planner"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'swarm_margn'"), std::string::npos) << e;
  EXPECT_NE(error_of(dir, "planer: {}\n").find("unknown key 'planer'"), std::string::npos);
}

TEST(Params, AWrongTypeOrAValueOutOfItsRangeIsAnErrorThatNamesTheKey) {
  const TempDir dir;
  const std::string type = error_of(dir, "guidance:\n  rate_hz: fast\n");
  EXPECT_NE(type.find("p.yaml: guidance.rate_hz"), std::string::npos) << type;
  const std::string list = error_of(dir, "agent:\n  local_map:\n    size: [10, 10]\n");
  EXPECT_NE(list.find("agent.local_map.size: expected a list of 3 numbers"), std::string::npos) << list;
  const std::string range = error_of(dir, "agent:\n  rate_hz: -5\n");
  EXPECT_NE(range.find("agent.rate_hz: must be > 0"), std::string::npos) << range;
  EXPECT_EQ(error_of(dir, "agent:\n  rate_hz: 10\n"), "");
}

TEST(Params, AFileOverridesOnlyTheKeysItHolds) {
  const TempDir dir;
  const Params p = dg::params::load(
      dg::params::defaults(), dir.write("p.yaml", "agent:\n  planner:\n    swarm_margin: 0.3\nmap:\n  rate_hz: 4\n"));
  EXPECT_EQ(p.agent.planner.swarm_margin, 0.3);
  EXPECT_EQ(p.map_rate_hz, 4.0);
  Params expected = dg::params::defaults();
  expected.agent.planner.swarm_margin = 0.3;
  expected.map_rate_hz = 4.0;
  EXPECT_EQ(dg::params::to_yaml(p), dg::params::to_yaml(expected));
}

TEST(Params, AScenariosSectionOverridesTheDefaultsAndAGivenFileOverridesTheScenario) {
  const TempDir dir;
  std::ifstream in(DG_SCENARIOS_DIR "/diamond4-leave.yaml");
  const std::string scenario((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string file =
      dir.write("s.yaml", scenario + "\nparams:\n  agent:\n    planner:\n      swarm_margin: 0.25\n");
  const auto sc = dg::scenario::load_scenario(file);
  EXPECT_EQ(sc.params.agent.planner.swarm_margin, 0.25);
  EXPECT_EQ(sc.params.guidance.margin, dg::params::defaults().guidance.margin);
  const Params run = dg::params::load(sc.params, dir.write("p.yaml", "agent: {planner: {swarm_margin: 0.35}}\n"));
  EXPECT_EQ(run.agent.planner.swarm_margin, 0.35);
  // A typo in a scenario's section stops the scenario from loading, naming its key.
  const std::string bad = dir.write("bad.yaml", scenario + "\nparams:\n  guidance:\n    margn: 0.2\n");
  try {
    dg::scenario::load_scenario(bad);
    ADD_FAILURE() << "a scenario with an unknown parameter loaded";
  } catch (const dg::util::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: params.guidance: unknown key 'margn'"), std::string::npos)
        << e.what();
  }
}

TEST(Params, TheRunFoldersParamsReloadToTheSameValues) {
  const TempDir dir;
  Params flown = dg::params::defaults();
  flown.agent.planner.gentle_brakes = {0.5, 1.0 / 3.0, 0.1};
  flown.agent.map.hit = 0.7f;
  flown.host.vehicle_timeout_s = 0.8;
  dg::runner::Recording(dir.path.string()).params(flown);
  const Params back = dg::params::load(Params{}, (dir.path / "params.yaml").string());
  EXPECT_EQ(back.agent.planner.gentle_brakes, flown.agent.planner.gentle_brakes);
  EXPECT_EQ(back.agent.map.hit, flown.agent.map.hit);
  EXPECT_EQ(dg::params::to_yaml(back), dg::params::to_yaml(flown));
}

}  // namespace
