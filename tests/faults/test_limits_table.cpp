// One table of limits, one verdict: for each limit the file loaders and the message validators
// take the value at the limit and refuse the one beyond it, alike.
#include <gtest/gtest.h>

#include <cmath>

#include "dds/samples.hpp"
#include "faults/inputs.hpp"
#include "formation/shape.hpp"
#include "limits/limits.hpp"
#include "msgs/validate.hpp"

namespace dg::test {
namespace {

struct Row {
  std::string limit;
  double at, beyond;
  std::function<std::string(double)> loader;     // the ConfigError of a file with the value, or ""
  std::function<std::string(double)> validator;  // msgs::validate of a sample with it
};

std::string scenario_error(const std::string& text) {
  Folder folder;
  return load_error(folder.write("scenario.yaml", text));
}

std::string shape_error(const std::string& text) {
  Folder folder;
  const std::string file = folder.write("shape.yaml", text);
  return refusal([&] { formation::load_shape(file); }).message;
}

std::string number(double v) { return limits::number(v); }

// "[[x, y], ...]": n points on a circle of radius r about c.
std::string circle(double cx, double cy, double r, int n) {
  std::string out;
  for (int k = 0; k < n; ++k)
    out += (k ? ", [" : "[[") + number(cx + r * std::cos(2 * M_PI * k / n)) + ", " +
           number(cy + r * std::sin(2 * M_PI * k / n)) + "]";
  return out + "]";
}

msg::FormationShape shape_of(int layers, int vertices, int holes) {
  msg::FormationShape m = shape();
  m.layers().clear();
  for (int l = 0; l < layers; ++l) {
    msg::ShapeLayer layer;
    layer.z(l);
    layer.outer(ring(100, vertices));
    for (int h = 0; h < holes; ++h) {
      msg::Ring hole = ring(5, 8);
      for (auto& p : hole.points()) p.x(p.x() - 80 + 10 * h);
      layer.holes().push_back(hole);
    }
    m.layers().push_back(layer);
  }
  return m;
}

// `count` joiners on a grid 1 m apart, beside the hexagon's start.
std::string joiners(int count, int first_id) {
  std::string out;
  for (int i = 0; i < count; ++i)
    out += (i ? ", " : "") + std::string("{id: ") + std::to_string(first_id + i) + ", at: [" + number(-19 + i % 16) +
           ", " + number(6 + i / 16) + ", 1.5]}";
  return out;
}

std::vector<Row> rows() {
  using limits::kMaxAgentId, limits::kMaxAgents, limits::kMaxEventAgents, limits::kMaxLayers;
  using limits::kMaxVertices, limits::kMaxHoles;
  return {
      {"agent id", kMaxAgentId, kMaxAgentId + 1,
       [](double v) { return scenario_error(replaced(kScenario, "{id: 20,", "{id: " + number(v) + ",")); },
       [](double v) {
         auto m = join_event();
         m.agents()[0] = int(v);
         return msgs::validate(m);
       }},
      {"agents in a mission", kMaxAgents, kMaxAgents + 1,
       [](double v) {
         // At the slots of a square 30 m across, and no joiner.
         std::string text = replaced(kScenario, "count: 7", "count: " + number(v));
         text = replaced(text, "formation: hexagon, width: 3.5", "formation: square, width: 30");
         text = replaced(text, "center: [-7, 0, 1.5]", "center: [-20, 0, 1.5]");
         text = replaced(text, "[[-20, -10, 0], [20, 10, 4]]", "[[-40, -20, 0], [20, 20, 4]]");
         return scenario_error(replaced(text, "events:\n  - {t: 5.0, join: [{id: 20, at: [-10, 5, 1.5]}]}\n", ""));
       },
       [](double v) { return msgs::validate(assignment(0, int(v))); }},
      {"agents in an event", kMaxEventAgents, kMaxEventAgents + 1,
       [](double v) {
         std::string text = replaced(kScenario, "[[-20, -10, 0], [20, 10, 4]]", "[[-20, -10, 0], [20, 25, 4]]");
         text = replaced(text, "[{id: 20, at: [-10, 5, 1.5]}]", "[" + joiners(int(v), 100) + "]");
         return scenario_error(text);
       },
       [](double v) {
         auto m = join_event();
         m.agents().clear();
         m.positions().clear();
         for (int i = 0; i < int(v); ++i) m.agents().push_back(i), m.positions().push_back(v3(i, 0, 1.5));
         return msgs::validate(m);
       }},
      {"layers", kMaxLayers, kMaxLayers + 1,
       [](double v) {
         std::string text = "layers:\n";
         for (int l = 0; l < int(v); ++l)
           text += "  - {z: " + std::to_string(l) + ", polygon: " + circle(0, 0, 1, 6) + "}\n";
         return shape_error(text);
       },
       [](double v) { return msgs::validate(shape_of(int(v), 6, 0)); }},
      {"vertices", kMaxVertices, kMaxVertices + 1,
       [](double v) { return shape_error("layers: [{polygon: " + circle(0, 0, 100, int(v)) + "}]\n"); },
       [](double v) { return msgs::validate(shape_of(1, int(v), 0)); }},
      {"holes", kMaxHoles, kMaxHoles + 1,
       [](double v) {
         std::string holes;
         for (int h = 0; h < int(v); ++h) holes += (h ? ", " : "") + circle(-80 + 10 * h, 0, 4, 8);
         return shape_error("layers: [{polygon: " + circle(0, 0, 100, 64) + ", holes: [" + holes + "]}]\n");
       },
       [](double v) { return msgs::validate(shape_of(1, 64, int(v))); }},
      {"shape coordinate", limits::kMaxShapeCoordinate, 2 * limits::kMaxShapeCoordinate,
       [](double v) { return shape_error("layers: [{polygon: [[0, 0], [" + number(v) + ", 0], [0, 1e5]]}]\n"); },
       [](double v) {
         auto m = shape();
         m.layers()[0].outer().points()[0].x(v);
         return msgs::validate(m);
       }},
      {"formation width", limits::kMaxWidth, limits::kMaxWidth + 1,
       [](double v) {
         return scenario_error(
             replaced(kScenario, "{shape: hexagon, h: 1.5}", "{shape: hexagon, width: " + number(v) + "}"));
       },
       [](double v) {
         auto m = shape();
         m.width(v);
         return msgs::validate(m);
       }},
      {"v_max", limits::kMaxSpeed, limits::kMaxSpeed + 0.5,
       [](double v) { return scenario_error(replaced(kScenario, "v_max: 2.0", "v_max: " + number(v))); },
       [](double v) {
         auto m = goal();
         m.v_max(v);
         return msgs::validate(m);
       }},
      {"a_max", limits::kMaxAcceleration, limits::kMaxAcceleration + 0.5,
       [](double v) { return scenario_error(replaced(kScenario, "a_max: 7.0", "a_max: " + number(v))); },
       [](double v) {
         auto m = goal();
         m.a_max(v);
         return msgs::validate(m);
       }},
      // The box's corner: the loader's world and the swarm map's box (at 0.5 m voxels, so that a
      // box 1 km long fits the map's grid).
      {"world coordinate", limits::kMaxWorldCoordinate, limits::kMaxWorldCoordinate + 0.5,
       [](double v) {
         std::string text = replaced(kScenario, "[[-20, -10, 0]", "[[-" + number(v) + ", -10, 0]");
         return scenario_error(text + "params: {map: {resolution: 0.5}}\n");
       },
       [](double v) {
         auto m = occupancy_map();
         m.min().x(-v);
         return msgs::validate(m);
       }},
  };
}

TEST(LimitsTable, TheLoadersAndTheValidatorsAgreeOnEveryLimit) {
  for (const Row& row : rows()) {
    EXPECT_EQ(row.loader(row.at), "") << row.limit << " = " << row.at;
    EXPECT_EQ(row.validator(row.at), "") << row.limit << " = " << row.at;
    const std::string file = row.loader(row.beyond), sample = row.validator(row.beyond);
    EXPECT_NE(file, "") << row.limit << " = " << row.beyond;
    EXPECT_NE(sample, "") << row.limit << " = " << row.beyond;
    std::printf("%s: %s accepted; %s refused:\n  file:   %s\n  sample: %s\n", row.limit.c_str(), number(row.at).c_str(),
                number(row.beyond).c_str(), file.c_str(), sample.c_str());
  }
}

}  // namespace
}  // namespace dg::test
