#include <gtest/gtest.h>

#include <cstring>

#include "checks.hpp"
#include "formation/paas.hpp"

namespace dg::formation {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Smallest 3-D distance between the slots at the formation's own scale, computed here from the
// definition rather than by the library.
double spacing_at_scale(const Formation& f) {
  const double s = f.r / f.r0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < f.slots.size(); ++a)
    for (std::size_t b = a + 1; b < f.slots.size(); ++b) {
      const Vector3d u = f.slots[a].offset, w = f.slots[b].offset;
      d = std::min(d, Vector3d(s * (u.x() - w.x()), s * (u.y() - w.y()), u.z() - w.z()).norm());
    }
  return d;
}

void expect_quality(const Shape& shape, int n, const FormationParams& params = {}) {
  SCOPED_TRACE(shape.name() + " n = " + std::to_string(n));
  const Formation f = make_formation(shape, n, params);
  ASSERT_EQ(f.slots.size(), static_cast<std::size_t>(n));
  int total = 0;
  for (const LayerSummary& l : f.layers) {
    EXPECT_GE(l.count, 1);
    total += l.count;
  }
  EXPECT_EQ(total, n);
  // The offsets are taken from the slots' centroid (decisions.md D44): the centroid in the
  // normalized shape, found here from the slots' own shape coordinates, maps each back.
  const Circle& circle = shape.circumcircle();
  Vector2d centroid = Vector2d::Zero();
  Vector3d mean = Vector3d::Zero();
  for (const Slot& s : f.slots) {
    centroid += (s.shape_xy - circle.centre) / (circle.radius * n);
    mean += s.offset / n;
  }
  EXPECT_LT(mean.norm(), 1e-12 * f.r0);
  for (const Slot& s : f.slots) {
    const Region& region = shape.layers()[s.layer].region;
    // Inside its polygon and outside its holes, in the shape's own coordinates, by winding number.
    EXPECT_TRUE(test::inside_region(region, s.shape_xy)) << s.shape_xy.transpose();
    EXPECT_GT(boundary_distance(region, s.shape_xy), 0.0);
    const Vector2d unit = s.offset.head<2>() / f.r0 + centroid;
    EXPECT_LT((shape.to_shape(unit) - s.shape_xy).norm(), 1e-9 * circle.radius);
    EXPECT_LE(unit.norm(), 1 + 1e-9);  // within the circumscribed circle
    EXPECT_DOUBLE_EQ(s.offset.z(), f.layers[s.layer].z);
    // Heights keep the shape's spacing, in metres.
    EXPECT_NEAR(s.offset.z() - f.layers[0].z, shape.layers()[s.layer].z - shape.layers()[0].z, 1e-12);
  }
  EXPECT_DOUBLE_EQ(f.l_s, 2 * params.h * params.r_agent);
  EXPECT_NEAR(f.r, f.r0 * f.l_s / f.l_min, 1e-12 * f.r);
  if (n > 1) {
    EXPECT_GE(spacing_at_scale(f), f.l_s * (1 - 1e-12));
  }
  const double converged = converged_energy(shape, n, params);
  EXPECT_LE(f.energy, 1.01 * converged);
  EXPECT_GE(f.energy, 0.99 * converged);
}

class EveryBuiltin : public testing::TestWithParam<std::string> {};

TEST_P(EveryBuiltin, QualityForOneToHundredTwentyAgents) {
  const Shape shape = builtin_shape(GetParam());
  for (int n = static_cast<int>(shape.layers().size()); n <= 120; ++n) expect_quality(shape, n);
}

INSTANTIATE_TEST_SUITE_P(Formation, EveryBuiltin, testing::ValuesIn(builtin_shape_names()),
                         [](const auto& info) { return info.param; });

TEST(Partition, ShapeFileWithHoleAndThreeLayers) {
  expect_quality(load_shape(DG_SHAPES_DIR "/ring.yaml"), 37);
  expect_quality(load_shape(DG_SHAPES_DIR "/pyramid.yaml"), 41);
}

TEST(Partition, LargestRemainderWithAtLeastOnePerLayer) {
  EXPECT_EQ(allocate_layers({47, 33, 20}, 7), (std::vector<int>{3, 2, 2}));
  EXPECT_EQ(allocate_layers({1, 2}, 3), (std::vector<int>{1, 2}));
  EXPECT_EQ(allocate_layers({1, 100}, 2), (std::vector<int>{1, 1}));
  EXPECT_EQ(allocate_layers({1, 100, 1}, 5), (std::vector<int>{1, 3, 1}));
  EXPECT_EQ(allocate_layers({5}, 1), std::vector<int>{1});
  EXPECT_THROW(allocate_layers({1, 1, 1}, 2), FormationError);
  EXPECT_THROW(allocate_layers({1}, 0), FormationError);
  EXPECT_THROW(allocate_layers({1, 0}, 4), FormationError);
}

TEST(Partition, NaturalCounts) {
  const Formation hex = make_formation(builtin_shape("hexagon"), 7);  // one slot at the centre
  int centre = 0;
  for (const Slot& s : hex.slots) centre += s.offset.head<2>().norm() < 0.05 * hex.r0;
  EXPECT_EQ(centre, 1);
  const Formation diamond = make_formation(builtin_shape("diamond4"), 4);  // on the axes, as a diamond
  for (const Slot& s : diamond.slots)
    EXPECT_LT(std::min(std::abs(s.offset.x()), std::abs(s.offset.y())), 0.05 * diamond.r0) << s.offset.transpose();
  const Formation square = make_formation(builtin_shape("square"), 4);  // a 2 × 2 grid
  for (const Slot& s : square.slots)
    EXPECT_NEAR(std::abs(s.offset.x()), std::abs(s.offset.y()), 0.05 * square.r0) << s.offset.transpose();
  const Formation frustum = make_formation(builtin_shape("frustum"), 12);
  EXPECT_EQ(frustum.layers[0].count, 8);
  EXPECT_EQ(frustum.layers[1].count, 4);
}

TEST(Partition, ScaleActsOnXyOnlyAndDoesNotDependOnR0) {
  FormationParams a, b;
  b.r0 = 3.7;
  const Shape shape = builtin_shape("frustum", 1.2);
  const Formation fa = make_formation(shape, 30, a), fb = make_formation(shape, 30, b);
  EXPECT_NEAR(fa.r, fb.r, 1e-12 * fa.r);
  for (std::size_t i = 0; i < fa.slots.size(); ++i) {
    EXPECT_NEAR((fb.slots[i].offset.head<2>() - 3.7 * fa.slots[i].offset.head<2>()).norm(), 0.0, 1e-12);
    EXPECT_EQ(fb.slots[i].offset.z(), fa.slots[i].offset.z());
  }
  EXPECT_NEAR(fa.layers[1].z - fa.layers[0].z, 1.2, 1e-12);  // d_z apart, never scaled
  const DvsState dvs{Vector3d(1, 2, 3), 2.5, 1.4};
  const Slot& s = fb.slots[5];
  const double k = 2.5 / 3.7;
  EXPECT_TRUE(slot_world(fb, s, dvs)
                  .isApprox(Vector3d(1 + 1.4 * k * s.offset.x(), 2 + k / 1.4 * s.offset.y(), 3 + s.offset.z()), 1e-14));
}

TEST(Partition, CrossLayerPairsCountWhenLayersAreCloserThanLs) {
  FormationParams p;
  p.r_agent = 0.45;  // l_s = 1.35 m > d_z = 1 m
  const Formation f = make_formation(builtin_shape("frustum"), 12, p);
  const double d = spacing_at_scale(f);
  EXPECT_GE(d, f.l_s * (1 - 1e-12));
  EXPECT_LE(d, f.l_s * (1 + 1e-9));  // and r is no larger than needed
  expect_quality(builtin_shape("frustum"), 12, p);
}

TEST(Partition, OneAgentGetsItsOwnSafetySphere) {
  const Formation f = make_formation(builtin_shape("heart"), 1);
  EXPECT_DOUBLE_EQ(f.r, f.l_s / 2);
}

TEST(Partition, DensityPullsSlotsToTheDenseSide) {
  FormationParams p;
  p.lloyd.density = [](const Vector2d& u) { return u.x() < 0 ? 4.0 : 1.0; };
  const Formation f = make_formation(builtin_shape("square"), 40, p);
  int left = 0;
  for (const Slot& s : f.slots) left += s.offset.x() < 0;
  EXPECT_GE(left, 24);  // CVT point density ∝ ρ^(1/2) in the plane: about 2/3 where ρ = 4
  p.lloyd.density = [](const Vector2d&) { return -1.0; };
  EXPECT_THROW(make_formation(builtin_shape("square"), 10, p), FormationError);
}

TEST(Partition, BadCountsAndParamsAreClearErrors) {
  EXPECT_THROW(make_formation(builtin_shape("heart"), 0), FormationError);
  EXPECT_THROW(make_formation(builtin_shape("frustum"), 1), FormationError);  // n < layers
  FormationParams p;
  p.h = 0.5;
  EXPECT_THROW(make_formation(builtin_shape("heart"), 5, p), FormationError);
  p = {};
  p.r_agent = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_formation(builtin_shape("heart"), 5, p), FormationError);
  p = {};
  p.lloyd.min_samples = 0;
  p.lloyd.samples_per_agent = 0;
  EXPECT_THROW(make_formation(builtin_shape("heart"), 5, p), FormationError);
}

bool same_bits(const Formation& a, const Formation& b) {
  if (a.slots.size() != b.slots.size() || std::memcmp(&a.r, &b.r, sizeof a.r) ||
      std::memcmp(&a.energy, &b.energy, sizeof a.energy))
    return false;
  for (std::size_t i = 0; i < a.slots.size(); ++i)
    if (std::memcmp(a.slots[i].offset.data(), b.slots[i].offset.data(), 3 * sizeof(double)) ||
        a.slots[i].layer != b.slots[i].layer)
      return false;
  return true;
}

TEST(Partition, Deterministic) {
  for (const char* name : {"heart", "frustum"}) {
    const Formation a = make_formation(builtin_shape(name), 57);
    make_formation(builtin_shape("pentagram"), 33);  // unrelated work in between changes nothing
    EXPECT_TRUE(same_bits(a, make_formation(builtin_shape(name), 57))) << name;
  }
}

}  // namespace
}  // namespace dg::formation
