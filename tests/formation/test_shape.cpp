#include <gtest/gtest.h>

#include <filesystem>

#include "formation/paas.hpp"
#include "util/yaml.hpp"

namespace dg::formation {
namespace {

using util::ConfigError;
using util::Yaml;

Shape parse(const std::string& text, double d_z = kDefaultLayerSpacing) {
  return parse_shape(Yaml::parse(text, "shape.yaml"), d_z);
}

void expect_config_error(const std::string& text, const std::vector<std::string>& parts) {
  try {
    parse(text);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const ConfigError& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(Shape, BuiltinsAreNormalizedToUnitCircumradius) {
  for (const std::string& name : builtin_shape_names()) {
    const Shape s = builtin_shape(name);
    EXPECT_EQ(s.name(), name);
    double far = 0;
    for (std::size_t k = 0; k < s.layers().size(); ++k)
      for (const Eigen::Vector2d& u : s.unit_region(k).outer) far = std::max(far, u.norm());
    EXPECT_NEAR(far, 1.0, 1e-9) << name;
  }
  EXPECT_THROW(builtin_shape("circle"), FormationError);
}

TEST(Shape, FrustumIsTwoLayersOneDzApartWithAreasTwoToOne) {
  const Shape s = builtin_shape("frustum", 1.3);
  ASSERT_EQ(s.layers().size(), 2u);
  EXPECT_DOUBLE_EQ(s.layers()[1].z - s.layers()[0].z, 1.3);
  EXPECT_NEAR(area(s.layers()[0].region) / area(s.layers()[1].region), 2.0, 1e-9);
  EXPECT_EQ(allocate_layers({area(s.layers()[0].region), area(s.layers()[1].region)}, 12), (std::vector<int>{8, 4}));
}

TEST(Shape, SolidsAreSlicedEveryDz) {
  const Region base{{{-2, -2}, {2, -2}, {2, 2}, {-2, 2}}, {}};
  const auto layers = slice_frustum(base, 0.5, 2.5, 1.0);
  ASSERT_EQ(layers.size(), 3u);  // t = 0, 1, 2
  EXPECT_DOUBLE_EQ(layers[2].z, 2.0);
  EXPECT_NEAR(area(layers[2].region), 16 * std::pow(1 - 0.5 * 2 / 2.5, 2), 1e-12);
  EXPECT_EQ(slice_frustum(base, 1.0, 0.5, 1.0).size(), 1u);
  // A cone to its apex ends in a zero-area layer.
  EXPECT_THROW(Shape("cone", slice_frustum(base, 0.0, 2.0, 1.0)), FormationError);
  EXPECT_THROW(slice_frustum(base, 1.0, 1.0, 0.0), FormationError);
}

TEST(Shape, ParsesLayersWithHolesAndSolids) {
  const Shape ring = parse(R"(
name: ring
layers:
  - z: 0.5
    polygon: [[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]
    holes: [[[3, 3], [7, 3], [7, 7], [3, 7]]]
)");
  EXPECT_EQ(ring.name(), "ring");
  ASSERT_EQ(ring.layers().size(), 1u);
  EXPECT_EQ(ring.layers()[0].region.outer.size(), 4u);  // the closing repeat is dropped
  EXPECT_DOUBLE_EQ(area(ring.layers()[0].region), 84);
  EXPECT_NEAR(ring.circumcircle().radius, std::sqrt(50.0), 1e-9);

  const Shape prism = parse("solid: {kind: prism, polygon: [[0, 0], [1, 0], [0, 1]], height: 2.0}", 0.8);
  EXPECT_EQ(prism.layers().size(), 3u);  // z = 0, 0.8, 1.6
  EXPECT_EQ(prism.name(), "shape.yaml");
  const Shape frustum =
      parse("solid: {kind: frustum, polygon: [[-1, -1], [1, -1], [1, 1], [-1, 1]], height: 1, top_scale: 0.5}");
  EXPECT_NEAR(area(frustum.layers()[1].region), 1.0, 1e-12);
}

TEST(Shape, BadFilesNameTheFileTheKeyAndTheReason) {
  expect_config_error("name: x\n", {"shape.yaml", "exactly one of 'layers' or 'solid'"});
  expect_config_error("layers: [{z: 0}]\n", {"layers[0].polygon", "missing"});
  expect_config_error("layers: [{polygon: [[0, 0], [1, 0], [0, 1]], colour: red}]\n",
                      {"layers[0].colour", "unknown key"});
  expect_config_error("layers: [{polygon: [[0, 0], [1, 0, 2], [0, 1]]}]\n", {"layers[0].polygon[1]", "[x, y]"});
  expect_config_error("layers: [{polygon: [[0, 0], [2, 2], [2, 0], [0, 2]]}]\n", {"layers[0]", "self-intersecting"});
  expect_config_error("layers: [{polygon: [[0, 0], [1, 1], [2, 2]]}]\n", {"layers[0]", "zero area"});
  expect_config_error("layers: [{polygon: [[0, 0], [4, 0], [4, 4]], holes: [[[5, 5], [6, 5], [6, 6]]]}]\n",
                      {"layers[0]", "outside the outer ring"});
  expect_config_error("solid: {kind: cylinder, polygon: [[0, 0], [1, 0], [0, 1]], height: 1}\n",
                      {"solid.kind", "frustum or prism"});
  expect_config_error("solid: {kind: prism, polygon: [[0, 0], [1, 0], [0, 1]], height: 1, top_scale: 2}\n",
                      {"solid.top_scale", "unknown key"});
  expect_config_error("solid: {kind: frustum, polygon: [[0, 0], [1, 0], [0, 1]], height: 2}\n",
                      {"solid.top_scale", "missing"});
  expect_config_error("solid: {kind: frustum, polygon: [[0, 0], [1, 0], [0, 1]], height: 2, top_scale: 0}\n",
                      {"solid", "layer 2", "zero area"});
  expect_config_error("solid: {kind: prism, polygon: [[0, 0], [1, 0], [0, 1]], height: -1}\n", {"solid", "height"});
}

TEST(Shape, LoadsBuiltinsByNameAndRejectsUnknownNames) {
  EXPECT_EQ(load_shape("heart").name(), "heart");
  try {
    load_shape("no-such-shape");
    ADD_FAILURE();
  } catch (const FormationError& e) {
    EXPECT_NE(std::string(e.what()).find("pentagram"), std::string::npos) << e.what();
  }
}

TEST(Shape, ShippedShapeFilesLoadAndPartition) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DG_SHAPES_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const Shape s = load_shape(entry.path().string());
    const Formation f = make_formation(s, 20);
    EXPECT_EQ(f.slots.size(), 20u) << entry.path();
    EXPECT_GE(min_spacing(f), f.l_s * (1 - 1e-12)) << entry.path();
  }
  EXPECT_GT(files, 0);
}

}  // namespace
}  // namespace dg::formation
