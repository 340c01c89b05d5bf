#include "scenario/scenario.hpp"

#include "util/yaml.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace dg::scenario {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

const std::string kScenarios = DG_SCENARIOS_DIR;
const std::string kDeploy = fs::path(kScenarios).parent_path().string();

// A valid scenario; each error test changes one thing.
const std::string kBase = R"(
name: test
seed: 7
time_scale: 1.0
agents: {count: 7, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-7, 0, 1.5], formation: hexagon, width: 3.5}}
formation: {shape: hexagon, h: 1.5}
world:
  bounds: [[-20, -10, 0], [20, 10, 4]]
  obstacles:
    - {type: gap_wall, x: 0.0, width: 2.0, thickness: 0.4, center_y: 0.0}
    - {type: box, min: [10, -1, 0], max: [11, 1, 4]}
goal: [7, 0, 1.5]
events:
  - {t: 12.0, leave: [3, 20]}
  - {t: 5.0, join: [{id: 20, at: [-10, 5, 1.5]}]}
limits: {time: 60}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test text lacks '" + from + "'");
  return text.replace(at, from.size(), to);
}

Scenario parse(const std::string& text, const std::string& base_dir = kDeploy) {
  return parse_scenario(util::Yaml::parse(text, "mem.yaml"), base_dir);
}

// The message of the ConfigError `text` raises ("" if none).
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const util::ConfigError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONFIG_ERROR(text, key)                                   \
  do {                                                                   \
    const std::string msg = error_of(text);                              \
    EXPECT_NE(msg.find("mem.yaml: " key ":"), std::string::npos) << msg; \
  } while (0)

TEST(Scenario, ParsesAndResolvesTheDesignExample) {
  const Scenario s = parse(kBase);
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.agents.count, 7);
  EXPECT_EQ(s.shape.name(), "hexagon");
  EXPECT_DOUBLE_EQ(s.safety_spacing(), 0.6);
  EXPECT_EQ(s.goal, Vector3d(7, 0, 1.5));
  EXPECT_LT(s.world.distance(Vector3d(0, 3, 1.5)), 0.0);  // inside the wall, beside the opening
  ASSERT_EQ(s.start.size(), 7u);
  double y_lo = 1e9, y_hi = -1e9;
  for (const Vector3d& p : s.start) {
    y_lo = std::min(y_lo, p.y());
    y_hi = std::max(y_hi, p.y());
    EXPECT_DOUBLE_EQ(p.z(), 1.5);
    EXPECT_LT((p - Vector3d(-7, 0, 1.5)).norm(), 3.5);
  }
  EXPECT_NEAR(y_hi - y_lo, 3.5, 1e-9);  // scaled to width across y
}

TEST(Scenario, EventsAreSortedIdentifiedAndReplayed) {
  const Scenario s = parse(kBase);
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_DOUBLE_EQ(s.events[0].t, 5.0);
  EXPECT_EQ(s.events[0].event.kind, formation::SwarmEvent::Kind::Join);
  EXPECT_EQ(s.events[0].event.agents, std::vector<int>{20});
  EXPECT_EQ(s.events[0].event.positions.at(0), Vector3d(-10, 5, 1.5));
  EXPECT_EQ(s.events[1].event.kind, formation::SwarmEvent::Kind::Leave);
  EXPECT_EQ(s.events[1].event.agents, (std::vector<int>{3, 20}));
  EXPECT_NE(s.events[0].event.id, s.events[1].event.id);
  EXPECT_EQ(s.agents_at(0.0), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(s.agents_at(5.0), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 20}));
  EXPECT_EQ(s.agents_at(60.0), (std::vector<int>{0, 1, 2, 4, 5, 6}));
}

TEST(Scenario, TheDisturbanceIsTheDefaultLevelUnlessTheFileNamesOne) {
  EXPECT_EQ(parse(kBase).disturbance, sim::kDefaultLevel);
  EXPECT_EQ(parse(kBase + "disturbance: gusty\n").disturbance, sim::Level::Gusty);
  const std::string msg = error_of(kBase + "disturbance: windy\n");
  EXPECT_NE(msg.find("mem.yaml: disturbance: expected ideal, indoor, outdoor or gusty"), std::string::npos) << msg;
}

TEST(Scenario, OneAgentStartsAtTheCentre) {
  const Scenario s = parse(replaced(replaced(kBase, "count: 7", "count: 1"), "leave: [3, 20]", "leave: [20]"));
  ASSERT_EQ(s.start.size(), 1u);
  EXPECT_NEAR((s.start[0] - Vector3d(-7, 0, 1.5)).norm(), 0.0, 1e-12);
}

TEST(Scenario, ShapeFileIsRelativeToTheScenario) {
  const std::string text =
      replaced(kBase, "formation: {shape: hexagon, h: 1.5}", "formation: {shape_file: shapes/ring.yaml, h: 1.5}");
  EXPECT_NE(parse(text, kDeploy).shape.name(), "hexagon");
  const std::string msg = [&] {
    try {
      parse(text, kScenarios);  // no shapes/ there
    } catch (const util::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(msg.find("mem.yaml: formation.shape_file:"), std::string::npos) << msg;
}

TEST(ScenarioErrors, NameFileKeyAndReason) {
  EXPECT_CONFIG_ERROR(replaced(kBase, "radius: 0.2", "radious: 0.2"), "agents.radious");  // typo
  EXPECT_CONFIG_ERROR(replaced(kBase, "count: 7", "count: 0"), "agents.count");
  EXPECT_CONFIG_ERROR(replaced(kBase, "radius: 0.2", "radius: -0.2"), "agents.radius");
  EXPECT_CONFIG_ERROR(replaced(kBase, "v_max: 2.0", "v_max: 0"), "agents.v_max");
  EXPECT_CONFIG_ERROR(replaced(kBase, "a_max: 7.0", "a_max: 0"), "agents.a_max");
  EXPECT_CONFIG_ERROR(replaced(kBase, "time_scale: 1.0", "time_scale: 1.5"), "time_scale");
  EXPECT_CONFIG_ERROR(replaced(kBase, "time_scale: 1.0", "time_scale: 0"), "time_scale");
  EXPECT_CONFIG_ERROR(replaced(kBase, "goal: [7, 0, 1.5]", "goal: [10.5, 0, 1.5]"), "goal");  // in the box
  EXPECT_CONFIG_ERROR(replaced(kBase, "goal: [7, 0, 1.5]", "goal: [9.85, 0, 1.5]"), "goal");  // 0.15 m off it
  EXPECT_CONFIG_ERROR(replaced(kBase, "goal: [7, 0, 1.5]", "goal: [30, 0, 1.5]"), "goal");    // outside bounds
  EXPECT_CONFIG_ERROR(replaced(kBase, "center: [-7, 0, 1.5]", "center: [10.5, 0, 1.5]"), "agents.start");
  EXPECT_CONFIG_ERROR(replaced(kBase, "width: 3.5", "width: 1.0"), "agents.start.width");  // < l_s apart
  EXPECT_CONFIG_ERROR(replaced(kBase, "formation: hexagon, width", "formation: hexagone, width"),
                      "agents.start.formation");
  EXPECT_CONFIG_ERROR(replaced(kBase, "{shape: hexagon, h: 1.5}", "{shape: hexagon, shape_file: x.yaml}"), "formation");
  EXPECT_CONFIG_ERROR(replaced(kBase, "{shape: hexagon, h: 1.5}", "{shape: shapes/ring.yaml}"), "formation.shape");
  EXPECT_CONFIG_ERROR(replaced(kBase, "h: 1.5", "h: 0.5"), "formation.h");
  EXPECT_CONFIG_ERROR(replaced(kBase, "h: 1.5", "h: 1.5, width: -2"), "formation.width");
  EXPECT_CONFIG_ERROR(replaced(kBase, "time: 60", "time: 10"), "events[0].t");  // leave at 12 > limit
  EXPECT_CONFIG_ERROR(replaced(kBase, "limits: {time: 60}", ""), "limits");
}

TEST(ScenarioErrors, EventTimelineIsChecked) {
  // Leave before the join that brings agent 20 in.
  EXPECT_CONFIG_ERROR(replaced(kBase, "t: 12.0", "t: 4.0"), "events[0].leave[1]");
  // Join of an agent that is already flying.
  EXPECT_CONFIG_ERROR(replaced(kBase, "{id: 20, at", "{id: 6, at"), "events[1].join[0].id");
  // Join into an obstacle.
  EXPECT_CONFIG_ERROR(replaced(kBase, "at: [-10, 5, 1.5]", "at: [0, 5, 1.5]"), "events[1].join[0].at");
  // Two joiners at one spot.
  EXPECT_CONFIG_ERROR(
      replaced(kBase, "{id: 20, at: [-10, 5, 1.5]}", "{id: 20, at: [-10, 5, 1.5]}, {id: 21, at: [-10, 5.3, 1.5]}"),
      "events[1].join[1].at");
  EXPECT_CONFIG_ERROR(replaced(kBase, "{t: 12.0, leave: [3, 20]}", "{t: 12.0, leave: [3], join: []}"), "events[0]");
  EXPECT_CONFIG_ERROR(replaced(kBase, "leave: [3, 20]", "leave: [0, 1, 2, 3, 4, 5, 6, 20]"), "events[0].leave");
  EXPECT_CONFIG_ERROR(replaced(kBase, "{t: 12.0, leave", "{t: 12.0, when: 1, leave"), "events[0].when");
}

TEST(ScenarioErrors, MissingFileIsAConfigError) {
  EXPECT_THROW(load_scenario(kScenarios + "/no-such-scenario.yaml"), util::ConfigError);
}

std::vector<std::string> shipped() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(kScenarios))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ShippedScenarios, AllIssue7ScenariosAreThere) {
  std::vector<std::string> names;
  for (const auto& f : shipped()) names.push_back(fs::path(f).stem().string());
  EXPECT_EQ(names, (std::vector<std::string>{"diamond4-gap1.7", "diamond4-leave", "forest-random", "frustum12-two-gaps",
                                             "heart20-join-leave", "pentagram80-join-leave", "triangle3-join"}));
}

TEST(ShippedScenarios, LoadAndAreSafeToStart) {
  for (const std::string& file : shipped()) {
    SCOPED_TRACE(file);
    const Scenario s = load_scenario(file);
    EXPECT_EQ(s.name, fs::path(file).stem().string());
    const double r = s.agents.radius;
    ASSERT_EQ(s.start.size(), static_cast<std::size_t>(s.agents.count));
    Vector3d centre = Vector3d::Zero();
    for (const Vector3d& p : s.start) centre += p / s.agents.count;
    for (std::size_t i = 0; i < s.start.size(); ++i) {
      EXPECT_GT(s.world.distance(s.start[i]), r);
      EXPECT_TRUE(s.world.bounds().contains(s.start[i]));
      for (std::size_t j = 0; j < i; ++j) EXPECT_GE((s.start[i] - s.start[j]).norm(), s.safety_spacing());
      // The same formation at the goal is free too: the swarm can arrive there in shape.
      const Vector3d at_goal = s.start[i] - centre + s.goal;
      EXPECT_GT(s.world.distance(at_goal), r);
      EXPECT_TRUE(s.world.bounds().contains(at_goal));
    }
    for (std::size_t k = 0; k < s.events.size(); ++k) {
      EXPECT_GE(s.events[k].t, 0.0);
      EXPECT_LE(s.events[k].t, s.time_limit);
      if (k > 0) {
        EXPECT_LE(s.events[k - 1].t, s.events[k].t);
      }
      for (const Vector3d& p : s.events[k].event.positions) EXPECT_GT(s.world.distance(p), r);
    }
    EXPECT_GE(s.agents_at(s.time_limit).size(), s.shape.layers().size());
  }
}

TEST(ShippedScenarios, MatchThePaperExperiments) {
  const Scenario heart = load_scenario(kScenarios + "/heart20-join-leave.yaml");
  EXPECT_EQ(heart.agents.count, 20);
  EXPECT_EQ(heart.agents_at(1e9).size(), 20u + 4 + 6 - 3 - 4);
  EXPECT_EQ(heart.world.cylinders().size(), 30u);  // the forest between start and goal

  const Scenario star = load_scenario(kScenarios + "/pentagram80-join-leave.yaml");
  ASSERT_EQ(star.events.size(), 3u);
  EXPECT_DOUBLE_EQ(star.events[0].t, 17.64);
  EXPECT_EQ(star.events[0].event.agents.size(), 10u);
  EXPECT_DOUBLE_EQ(star.events[1].t, 19.65);
  EXPECT_EQ(star.events[1].event.agents.size(), 10u);
  EXPECT_DOUBLE_EQ(star.events[2].t, 35.31);
  EXPECT_EQ(star.events[2].event.agents.size(), 12u);

  const Scenario frustum = load_scenario(kScenarios + "/frustum12-two-gaps.yaml");
  EXPECT_EQ(frustum.shape.layers().size(), 2u);
  int upper = 0;
  for (const Vector3d& p : frustum.start) upper += p.z() > 2.0;
  EXPECT_EQ(upper, 4);                   // 8 below, 4 above
  EXPECT_GT(frustum.start[9].z(), 2.0);  // the leaver starts in the upper layer
  // start.center is the drones' centroid (decisions.md D44), set so that the layers fly at 1.5 m
  // and 2.5 m.
  Vector3d centroid = Vector3d::Zero();
  for (const Vector3d& p : frustum.start) {
    centroid += p / double(frustum.start.size());
    EXPECT_NEAR(p.z(), p.z() > 2.0 ? 2.5 : 1.5, 1e-4);
  }
  EXPECT_LT((centroid - Vector3d(-10, 0, 1.8333)).norm(), 1e-9);

  const Scenario gap = load_scenario(kScenarios + "/diamond4-gap1.7.yaml");
  double y_lo = 1e9, y_hi = -1e9;
  for (const Vector3d& p : gap.start) y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());
  EXPECT_NEAR(y_hi - y_lo, 3.5, 1e-9);
  EXPECT_EQ(gap.formation_params(gap.agents.radius).width, 3.5);  // and it stays that wide outside the gap
  EXPECT_GT(gap.world.distance(Vector3d(0, 0, 1.5)), 0.8);        // the opening is 1.7 m wide
  EXPECT_LT(gap.world.distance(Vector3d(0, 0.9, 1.5)), 0.0);
}

}  // namespace
}  // namespace dg::scenario
