#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "map/distance_field.hpp"

namespace {

using dg::map::DistanceField;
using dg::map::GridGeometry;
using Eigen::Vector3d;
using Eigen::Vector3i;

GridGeometry odd_grid() {
  GridGeometry g;
  g.origin = {-0.33, 0.21, 1.0};
  g.resolution = 0.1;
  g.size = {13, 17, 9};
  return g;
}

std::vector<std::uint8_t> random_occupancy(const GridGeometry& g, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution occ(density);
  std::vector<std::uint8_t> o(std::size_t(g.cells()));
  for (auto& v : o) v = occ(rng);
  return o;
}

// Definition of the field, by brute force: from a free cell centre to the nearest occupied centre;
// from an occupied one minus (the distance to the nearest free centre - one cell); clamped.
double brute_cell(const GridGeometry& g, const std::vector<std::uint8_t>& occ, const Vector3i& c, double cap) {
  const bool self = occ[std::size_t(g.index(c))];
  double best = std::numeric_limits<double>::infinity();
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x)
        if (bool(occ[std::size_t(g.index({x, y, z}))]) != self)
          best = std::min(best, (g.center({x, y, z}) - g.center(c)).norm());
  return self ? -std::min(best - g.resolution, cap) : std::min(best, cap);
}

// Distance from an arbitrary point to the nearest occupied centre.
double brute_point(const GridGeometry& g, const std::vector<std::uint8_t>& occ, const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x)
        if (occ[std::size_t(g.index({x, y, z}))]) best = std::min(best, (g.center({x, y, z}) - p).norm());
  return best;
}

TEST(DistanceField, CellValuesEqualBruteForceOnRandomGrids) {
  const GridGeometry g = odd_grid();
  int negative = 0;
  // A clamp below the grid's extent as well: the EDT drops parabolas beyond it.
  for (const double cap : {5.0, 0.35}) {
    for (const double density : {0.003, 0.05, 0.7}) {
      const auto occ = random_occupancy(g, density, unsigned(density * 1000));
      DistanceField f;
      f.compute(g, occ, cap);
      for (int z = 0; z < g.size.z(); ++z)
        for (int y = 0; y < g.size.y(); ++y)
          for (int x = 0; x < g.size.x(); ++x) {
            const double expected = brute_cell(g, occ, {x, y, z}, cap);
            negative += expected < 0;
            ASSERT_NEAR(f.at({x, y, z}), expected, 1e-5)
                << "cap " << cap << " density " << density << " cell " << x << " " << y << " " << z;
          }
    }
  }
  EXPECT_GT(negative, 0);  // the dense grid has cells inside occupied regions
}

TEST(DistanceField, ExactAlongLongAxes) {
  // Lines near the longest allowed (4096 cells), where the parabolas' values get large.
  GridGeometry g;
  g.resolution = 0.2;
  g.size = {4000, 2, 2};
  const auto occ = random_occupancy(g, 0.001, 6);
  DistanceField f;
  f.compute(g, occ, 1000.0);
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); x += 7)
        ASSERT_NEAR(f.at({x, y, z}), brute_cell(g, occ, {x, y, z}, 1000.0), 1e-3) << x;
}

TEST(DistanceField, InterpolatedValueWithinOneCellOfBruteForce) {
  const GridGeometry g = odd_grid();
  const auto occ = random_occupancy(g, 0.01, 3);
  DistanceField f;
  f.compute(g, occ, 5.0);
  std::mt19937 rng(4);
  const Eigen::AlignedBox3d box = g.box();
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(box.min()[a], box.max()[a])(rng);
    if (occ[std::size_t(g.index(g.cell(p)))]) continue;
    worst = std::max(worst, std::abs(f.distance(p) - brute_point(g, occ, p)));
  }
  EXPECT_LE(worst, g.resolution);
}

TEST(DistanceField, GradientMatchesFiniteDifferences) {
  const GridGeometry g = odd_grid();
  const auto occ = random_occupancy(g, 0.02, 9);
  DistanceField f;
  f.compute(g, occ, 5.0);
  std::mt19937 rng(2);
  // Stay off the cell-centre planes, where the trilinear gradient jumps.
  std::uniform_real_distribution<double> u(0.05, 0.95);
  const double h = 1e-6;
  for (int i = 0; i < 500; ++i) {
    const Vector3i c(std::uniform_int_distribution<int>(0, g.size.x() - 2)(rng),
                     std::uniform_int_distribution<int>(0, g.size.y() - 2)(rng),
                     std::uniform_int_distribution<int>(0, g.size.z() - 2)(rng));
    const Vector3d p = g.center(c) + g.resolution * Vector3d(u(rng), u(rng), u(rng));
    Vector3d grad;
    const double v = f.distance(p, &grad);
    EXPECT_DOUBLE_EQ(v, f.distance(p));
    for (int a = 0; a < 3; ++a) {
      const Vector3d e = h * Vector3d::Unit(a);
      EXPECT_NEAR(grad[a], (f.distance(p + e) - f.distance(p - e)) / (2 * h), 1e-4);
    }
  }
}

TEST(DistanceField, SolidBlockIsNegativeInsideAndZeroOnItsBoundaryCells) {
  GridGeometry g;
  g.resolution = 0.1;
  g.size = {20, 20, 20};
  std::vector<std::uint8_t> occ(std::size_t(g.cells()), 0);
  for (int z = 5; z < 12; ++z)
    for (int y = 5; y < 12; ++y)
      for (int x = 5; x < 12; ++x) occ[std::size_t(g.index({x, y, z}))] = 1;
  DistanceField f;
  f.compute(g, occ, 5.0);
  EXPECT_NEAR(f.at({8, 8, 8}), -0.3, 1e-6);                // 3 cells in from the boundary cells
  EXPECT_NEAR(f.distance({0.55, 0.85, 0.85}), 0.0, 1e-6);  // centre of a boundary cell
  EXPECT_NEAR(f.distance({0.3, 0.85, 0.85}), 0.25, 1e-6);
  EXPECT_NEAR(f.distance({0.6, 0.85, 0.85}), -0.05, 1e-6);
  Vector3d grad;
  f.distance({0.4, 0.85, 0.85}, &grad);
  EXPECT_NEAR(grad.x(), -1.0, 1e-6);  // points away from the block
}

TEST(DistanceField, ClampedAndFlatOutsideTheGrid) {
  GridGeometry g;
  g.resolution = 0.1;
  g.size = {10, 10, 10};
  std::vector<std::uint8_t> occ(std::size_t(g.cells()), 0);
  DistanceField f;
  f.compute(g, occ, 3.0);
  EXPECT_EQ(f.distance({0.5, 0.5, 0.5}), 3.0);  // nothing occupied
  occ[std::size_t(g.index({0, 0, 0}))] = 1;
  f.compute(g, occ, 0.5);
  EXPECT_EQ(f.at({9, 9, 9}), 0.5f);
  Vector3d grad(1, 1, 1);
  EXPECT_EQ(f.distance({-0.01, 0.05, 0.05}, &grad), 0.5);
  EXPECT_EQ(grad, Vector3d::Zero());
  EXPECT_THROW(f.compute(g, std::vector<std::uint8_t>(5), 1.0), std::invalid_argument);
  g.size = {1, 10, 10};
  EXPECT_THROW(f.compute(g, std::vector<std::uint8_t>(100), 1.0), std::invalid_argument);
  g.size = {4097, 2, 2};
  EXPECT_THROW(f.compute(g, std::vector<std::uint8_t>(4097 * 4), 1.0), std::invalid_argument);
}

}  // namespace
