// The absurd files of issue 35: each is refused by the loader naming the file, the key and the
// bound, in well under a second and before it builds what it asks for (a loose 5 s bound catches a
// hang, the 200 MB one a build; the numbers with dg-run: docs/decisions.md D40).
#include <gtest/gtest.h>

#include "faults/inputs.hpp"

namespace dg::test {
namespace {

// The scenario `text` in a file of its own is refused with every one of `parts` in the message.
void expect_refused(const Folder& folder, const std::string& text, const std::vector<std::string>& parts) {
  const std::string file = folder.write("scenario.yaml", text);
  const Refusal r = refusal([&] { scenario::load_scenario(file); });
  ASSERT_FALSE(r.message.empty()) << "accepted";
  EXPECT_NE(r.message.find(file), std::string::npos) << r.message;
  for (const std::string& p : parts) EXPECT_NE(r.message.find(p), std::string::npos) << r.message;
  EXPECT_LT(r.seconds, 5.0) << r.message;
  EXPECT_LT(peak_mb(), 200.0) << r.message;
}

std::string with_shape_file(const std::string& name) {
  return replaced(kScenario, "formation: {shape: hexagon, h: 1.5}", "formation: {shape_file: " + name + ", h: 1.5}");
}

TEST(FaultyFiles, APrismOfHeight1e9IsRefusedBeforeItsLayersAreBuilt) {
  Folder folder;
  folder.write("tall.yaml", "solid: {kind: prism, polygon: [[0, 0], [1, 0], [0, 1]], height: 1e9}\n");
  expect_refused(folder, with_shape_file("tall.yaml"),
                 {"formation.shape_file", "tall.yaml: solid.height", "1000000001 layers, more than the limit of 32"});
}

TEST(FaultyFiles, ACountOf100000AgentsIsRefused) {
  Folder folder;
  expect_refused(folder, replaced(kScenario, "count: 7", "count: 100000"),
                 {"agents.count", "100000 agents, more than the limit of 1024"});
}

TEST(FaultyFiles, AForestOf1e7TreesIsRefusedBeforeItGrows) {
  Folder folder;
  expect_refused(folder,
                 replaced(kScenario, "    - {type: gap_wall",
                          "    - {type: forest, seed: 3, count: 10000000, radius: [0.15, 0.3], region: [[2, -9], "
                          "[19, 9]]}\n    - {type: gap_wall"),
                 {"world.obstacles[0]", "10000000 obstacles, more than the limit of 1000"});
}

TEST(FaultyFiles, APolygonOf100000VerticesIsRefusedBeforeItIsRead) {
  Folder folder;
  std::string polygon;
  for (int i = 0; i < 100000; ++i) polygon += (i ? "," : "") + std::string("[1,2]");
  folder.write("many.yaml", "layers: [{polygon: [" + polygon + "]}]\n");
  expect_refused(folder, with_shape_file("many.yaml"),
                 {"many.yaml: layers[0].polygon", "100000 vertices, more than the limit of 1024"});
}

TEST(FaultyFiles, AFileAbove1MiBIsRefusedBeforeItIsParsed) {
  Folder folder;
  std::string list = "events:\n";
  while (list.size() <= (2u << 20)) list += "  - {t: 5.0, leave: [3]}\n";
  expect_refused(folder, replaced(kScenario, "events:\n", list), {"bytes, more than the limit of 1048576"});
}

TEST(FaultyFiles, WorldBoundsOf1e300AreRefused) {
  Folder folder;
  expect_refused(folder, replaced(kScenario, "[20, 10, 4]]", "[1e300, 10, 4]]"),
                 {"world.bounds", "x = 1e+300 m is outside ±1000 m"});
}

// Within the coordinate limit, a box too large for the swarm map's grid would still fail in flight.
TEST(FaultyFiles, WorldBoundsTooLargeForTheSwarmMapAreRefused) {
  Folder folder;
  expect_refused(folder, replaced(kScenario, "[[-20, -10, 0], [20, 10, 4]]", "[[-900, -10, 0], [900, 10, 4]]"),
                 {"world.bounds", "the swarm map's grid", "voxels on an axis, more than the limit of 4096"});
}

TEST(FaultyFiles, TwoIdenticalLayersAreRefused) {
  Folder folder;
  folder.write("twice.yaml",
               "layers:\n  - {z: 0, polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]}\n"
               "  - {z: 0, polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]}\n");
  expect_refused(folder, with_shape_file("twice.yaml"), {"twice.yaml: layers", "layers 0 and 1 are identical"});
}

// Two copies of a layer closer than l_s, with as many agents each, put two slots on one spot: only
// the mission's l_s and count say so. 7 agents split 4 + 3; the join makes it 4 + 4.
TEST(FaultyFiles, ACountPaasCannotFormIsRefusedAtTheEventThatReachesIt) {
  Folder folder;
  folder.write("close.yaml",
               "layers:\n  - {z: 0, polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]}\n"
               "  - {z: 0.3, polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]}\n");
  expect_refused(folder, with_shape_file("close.yaml"),
                 {"events[0].join", "cannot be formed by 8 agents", "two slots coincide"});
}

TEST(FaultyFiles, ASliverIsRefused) {
  Folder folder;
  folder.write("sliver.yaml", "layers: [{polygon: [[0, 0], [1, 0], [1, 1e-9], [0, 1e-9]]}]\n");
  expect_refused(folder, with_shape_file("sliver.yaml"),
                 {"sliver.yaml: layers[0]", "a sliver", "below the limit of 0.0001"});
}

TEST(FaultyFiles, AJoinOfId5000IsRefused) {
  Folder folder;
  expect_refused(folder, replaced(kScenario, "{id: 20, at", "{id: 5000, at"),
                 {"events[0].join[0].id", "agent ids are 0 to 4095, got 5000"});
}

TEST(FaultyFiles, AJoinOutsideTheWorldIsRefused) {
  Folder folder;
  expect_refused(folder, replaced(kScenario, "at: [-10, 5, 1.5]", "at: [1e300, 0, 1.5]"),
                 {"events[0].join[0].at", "outside the world bounds"});
}

TEST(FaultyFiles, AGoalOutsideTheWorldIsRefused) {
  Folder folder;
  expect_refused(folder, replaced(kScenario, "goal: [7, 0, 1.5]", "goal: [1e300, 0, 1.5]"),
                 {"goal", "outside the world bounds"});
}

}  // namespace
}  // namespace dg::test
