#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "map/path_search.hpp"
#include "support/wall_field.hpp"

namespace {

using dg::map::find_path;
using Eigen::Vector3d;
using Path = std::vector<Vector3d>;

double length(const Path& p) {
  double s = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) s += (p[k] - p[k - 1]).norm();
  return s;
}

// The least field value along the path, sampled every 2 cm.
double least_distance(const dg::map::DistanceField& field, const Path& p) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < p.size(); ++k)
    for (double u = 0.0; u <= 1.0; u += 0.02 / std::max(0.02, (p[k] - p[k - 1]).norm()))
      least = std::min(least, field.distance(p[k - 1] + u * (p[k] - p[k - 1])));
  return least;
}

TEST(FindPath, StraightInFreeSpace) {
  const auto field = dg::test::empty_field();
  const Vector3d start(-4, 0.1, 1), goal(4, 0.1, 1);
  const auto path = find_path(field, start, goal, 0.4);
  ASSERT_TRUE(path);
  EXPECT_EQ(path->front(), start);
  EXPECT_EQ(path->back(), goal);
  EXPECT_EQ(path->size(), 2u) << "no turns on a straight lattice line";
  EXPECT_EQ(*find_path(field, start, start + Vector3d(0.05, 0, 0), 0.4), (Path{start, start + Vector3d(0.05, 0, 0)}))
      << "one cell";
}

TEST(FindPath, ThroughAnOffsetGapKeepingTheClearance) {
  const auto field = dg::test::wall_field(0.8, 2.4);  // free centres y 0.9 .. 2.3, occupied 0.7 and 2.5
  const Vector3d start(-4, -1, 1), goal(4, -1, 1);
  const double clearance = 0.5;
  const auto path = find_path(field, start, goal, clearance);
  ASSERT_TRUE(path);
  EXPECT_GT(path->size(), 2u);
  // Inside the opening the path keeps 0.5 m from the occupied centres at y 0.7 and 2.5: y in [1.2, 2.0].
  for (const Vector3d& p : *path)
    if (std::abs(p.x()) < 0.2) {
      EXPECT_GE(p.y(), 1.2 - 1e-9);
      EXPECT_LE(p.y(), 2.0 + 1e-9);
    }
  // Between lattice points the interpolated field may dip, by less than a cell.
  EXPECT_GT(least_distance(field, *path), clearance - 0.2);
  // At least the two straight legs through the nearest passable point of the opening (x 0, y 1.2).
  const double shortest = 2.0 * std::hypot(4.0, 2.2);
  EXPECT_GE(length(*path), shortest - 0.3);
  EXPECT_LE(length(*path), 1.12 * shortest) << "the shortest lattice path, not a detour";
}

TEST(FindPath, NoneWhenTheOpeningIsNarrowerThanTheInflation) {
  // Free centres y -0.5 .. 0.5, occupied at ±0.7: the best centres in the opening, ±0.1, keep 0.6 m.
  const auto field = dg::test::wall_field(-0.6, 0.6);
  EXPECT_TRUE(find_path(field, {-4, 0, 1}, {4, 0, 1}, 0.55));
  EXPECT_FALSE(find_path(field, {-4, 0, 1}, {4, 0, 1}, 0.65)) << "the wall spans the whole grid";
  EXPECT_FALSE(find_path(field, {-4, 0, 1}, {0.3, 3, 1}, 0.3)) << "goal inside the inflated wall";
}

TEST(FindPath, ClimbsOutOfTheInflationAtTheStartNeverThroughTheWall) {
  const auto field = dg::test::wall_field(0.8, 2.4);
  const Vector3d start(-0.35, -1.0, 1.0);  // 0.25 m from the wall's occupied centres at x -0.1
  const auto path = find_path(field, start, {-4, -1, 1}, 0.6);
  ASSERT_TRUE(path) << "starts inside the inflation";
  EXPECT_GT(least_distance(field, *path), 0.2);
  for (const Vector3d& p : *path) EXPECT_LE(p.x(), -0.3 + 1e-9) << "stays on its side";
  // Into the wall the field falls: even from inside the inflation the path does not cross it.
  const auto across = find_path(field, start, {0.55, -1, 1}, 0.3);
  ASSERT_TRUE(across);
  EXPECT_GT(least_distance(field, *across), 0.0);
  EXPECT_GT(length(*across), 4.0) << "round through the opening";
}

TEST(FindPath, RejectsBadInput) {
  const auto field = dg::test::empty_field();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(find_path(field, {nan, 0, 1}, {4, 0, 1}, 0.4), std::invalid_argument);
  EXPECT_THROW(find_path(field, {-4, 0, 1}, {4, 0, 9}, 0.4), std::invalid_argument) << "goal above the grid";
  EXPECT_THROW(find_path(field, {-6, 0, 1}, {4, 0, 1}, 0.4), std::invalid_argument) << "start outside";
  EXPECT_THROW(find_path(field, {-4, 0, 1}, {4, 0, 1}, nan), std::invalid_argument);
}

}  // namespace
