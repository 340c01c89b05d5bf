#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "map/local_map.hpp"
#include "params/params.hpp"
#include "sim/lidar.hpp"

namespace {

using dg::map::CloudStatus;
using dg::map::LocalMap;
using dg::map::Occupancy;
using dg::map::Points;
using Eigen::Vector3d;
using Eigen::Vector3i;

// Obstacle faces off the 0.1 m lattice, as real ones are.
dg::sim::World scene() {
  dg::sim::World w(Eigen::AlignedBox3d(Vector3d(-20, -20, 0), Vector3d(20, 20, 4)));
  w.add(dg::sim::Box{{2.03, -1.47, 0}, {2.61, 1.12, 2.54}});
  w.add(dg::sim::Cylinder{{-1.52, 2.07}, 0.33, 0, 4});
  return w;
}

LocalMap scanned(const dg::sim::World& w, const Vector3d& pos, int scans) {
  dg::sim::LidarParams p = dg::params::defaults().lidar;
  p.range_noise = 0.0;
  dg::sim::Lidar lidar(p);
  LocalMap map(dg::params::defaults().agent.map);
  for (int i = 0; i < scans; ++i) {
    const auto s = lidar.scan(w, pos, Eigen::Quaterniond::Identity());
    EXPECT_EQ(map.insert(s.origin, s.points), CloudStatus::accepted);
  }
  return map;
}

TEST(LocalMap, DistanceFieldEqualsBruteForceOverItsOwnOccupancy) {
  const LocalMap map = scanned(scene(), {0, 0, 1.5}, 5);
  const auto& g = map.grid();
  // What the field takes as an obstacle: occupied cells, and unknown ones beside them horizontally
  // (unknown_margin).
  const auto solid = [&](const Vector3i& c) {
    const Occupancy o = map.occupancy(g.center(c));
    if (o != Occupancy::unknown) return o == Occupancy::occupied;
    for (int a = 0; a < 2; ++a)  // beside it: x and y
      for (int step : {-1, 1}) {
        Vector3i n = c;
        n[a] += step;
        if (g.contains(n) && map.occupancy(g.center(n)) == Occupancy::occupied) return true;
      }
    return false;
  };
  std::vector<Vector3d> occupied, free;
  int shaded = 0;
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Vector3d c = g.center({x, y, z});
        const bool s = solid({x, y, z});
        (s ? occupied : free).push_back(c);
        shaded += s && map.occupancy(c) == Occupancy::unknown;
      }
  ASSERT_GT(occupied.size(), 500u);
  ASSERT_GT(shaded, 100);  // the obstacles' hidden sides
  std::mt19937 rng(1);
  const auto nearest = [](const std::vector<Vector3d>& set, const Vector3d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : set) best = std::min(best, (q - p).norm());
    return best;
  };
  const double res = g.resolution, cap = map.params().max_distance;
  for (int i = 0; i < 300; ++i) {
    const Vector3i c(std::uniform_int_distribution<int>(0, g.size.x() - 1)(rng),
                     std::uniform_int_distribution<int>(0, g.size.y() - 1)(rng),
                     std::uniform_int_distribution<int>(0, g.size.z() - 1)(rng));
    const Vector3d p = g.center(c);
    const bool occ = solid(c);
    const double expected = occ ? -std::min(nearest(free, p) - res, cap) : std::min(nearest(occupied, p), cap);
    EXPECT_NEAR(map.field().at(c), expected, 1e-5);
    // Anywhere in the cell: within one cell of the exact distance to the occupied centres.
    const Vector3d q = p + 0.5 * res * Vector3d::Random();
    if (!occ && !solid(g.cell(q))) {
      EXPECT_LE(std::abs(map.distance(q) - std::min(nearest(occupied, q), cap)), res);
    }
  }
}

TEST(LocalMap, DistanceFieldMatchesTheWorldAlongTheSensorsLinesOfSight) {
  const dg::sim::World w = scene();
  const Vector3d pos(0, 0, 1.5);
  const LocalMap map = scanned(w, pos, 10);
  // Points between the sensor and what it sees, within 1 m of a surface, where the field matters
  // to the optimizer. The truth counts the ground the LiDAR sees: outside the blind disk under the
  // drone that its -30° lowest ray leaves.
  const double blind = (pos.z() - w.ground_z()) / std::tan(30.0 * M_PI / 180.0);
  const auto truth = [&](const Vector3d& q) {
    const double r = (q - pos).head<2>().norm(), h = q.z() - w.ground_z();
    return std::min(w.distance(q), r >= blind ? h : std::hypot(blind - r, h));
  };
  dg::sim::LidarParams p = dg::params::defaults().lidar;
  p.range_noise = 0.0;
  p.rays = 3000;
  p.seed = 99;
  dg::sim::Lidar probe(p);
  const auto rays = probe.scan(w, pos, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vector3d::UnitZ())));
  const double res = map.grid().resolution;
  double sum = 0.0;
  int n = 0, within = 0;
  for (const auto& hit : rays.points) {
    for (const double s : {0.5, 0.7, 0.85, 0.95}) {
      const Vector3d q = pos + s * (hit.cast<double>() - pos);
      const double t = truth(q);
      if (t > 1.0 || !map.grid().box().contains(q)) continue;
      const double e = std::abs(map.distance(q) - t);
      sum += e;
      within += e <= res;
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_LE(sum / n, 0.5 * res);
  // The rest lies near faces hidden from the sensor (the box's far sides, the tree's back).
  EXPECT_GE(double(within) / n, 0.98);
}

TEST(LocalMap, WindowFollowsTheDroneAndForgetsWhatItLeaves) {
  const dg::sim::World w = scene();
  LocalMap map = scanned(w, {0, 0, 1.5}, 3);
  const Vector3d face(2.05, 0.0, 1.0);  // inside the cell holding the box's near face
  ASSERT_EQ(map.occupancy(face), Occupancy::occupied);
  const double before = map.distance({1.5, 0.0, 1.0});
  EXPECT_NEAR(before, 0.53, 0.1);
  // 3 m on, the box is still in the window and still known without a new scan of it.
  ASSERT_EQ(map.insert({3.0, 0.0, 1.5}, {}), CloudStatus::accepted);
  EXPECT_NEAR(map.grid().box().center().x(), 3.0, 0.1);
  EXPECT_EQ(map.occupancy(face), Occupancy::occupied);
  EXPECT_FLOAT_EQ(map.distance({1.5, 0.0, 1.0}), before);
  EXPECT_EQ(map.occupancy({7.5, 0.0, 1.0}), Occupancy::unknown);  // entered the window unseen
  // 30 m on, it has left the window: unknown, and the field reads far.
  ASSERT_EQ(map.insert({30.0, 0.0, 1.5}, {}), CloudStatus::accepted);
  EXPECT_EQ(map.occupancy(face), Occupancy::unknown);
  EXPECT_EQ(map.distance({1.5, 0.0, 1.0}), map.params().max_distance);
  // Coming back, nothing of the old scans survives.
  ASSERT_EQ(map.insert({0.0, 0.0, 1.5}, {}), CloudStatus::accepted);
  EXPECT_EQ(map.occupancy(face), Occupancy::unknown);
}

TEST(LocalMap, AHitWinsOverRaysPassingThroughTheSameCellInOneScan) {
  LocalMap map(dg::params::defaults().agent.map);
  const Vector3d o(0.05, 0.05, 1.55);
  const Eigen::Vector3f near(2.05f, 0.05f, 1.55f), far(4.05f, 0.05f, 1.55f);
  // Many rays through the cell of `near`, one ending in it.
  Points pts(50, far);
  pts.push_back(near);
  ASSERT_EQ(map.insert(o, pts), CloudStatus::accepted);
  EXPECT_EQ(map.occupancy(near.cast<double>()), Occupancy::occupied);
  EXPECT_EQ(map.occupancy(far.cast<double>()), Occupancy::occupied);
  EXPECT_EQ(map.occupancy({1.05, 0.05, 1.55}), Occupancy::free);
  EXPECT_EQ(map.occupancy({1.05, 1.05, 1.55}), Occupancy::unknown);
}

TEST(LocalMap, RaysClearAnObstacleThatLeft) {
  dg::sim::World with = scene(), without(with.bounds());
  const Vector3d pos(0, 0, 1.5);
  dg::sim::LidarParams p = dg::params::defaults().lidar;
  p.range_noise = 0.0;
  dg::sim::Lidar lidar(p);
  LocalMap map(dg::params::defaults().agent.map);
  for (int i = 0; i < 3; ++i) map.insert(pos, lidar.scan(with, pos, Eigen::Quaterniond::Identity()).points);
  // The box's near face below the sensor: rays through it now reach the ground behind. (Above
  // the sensor nothing is behind it, and a ray without a return clears nothing.)
  std::vector<Vector3d> face;
  const auto& g = map.grid();
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y) {
      const Vector3d c = g.center({int(std::floor((2.05 - g.origin.x()) / g.resolution)), y, z});
      const bool on_box = c.y() > -1.47 && c.y() < 1.12 && c.z() > 0.2 && c.z() < 1.2;  // not the ground
      if (on_box && map.occupancy(c) == Occupancy::occupied) face.push_back(c);
    }
  ASSERT_GT(face.size(), 100u);
  for (int i = 0; i < 20; ++i) map.insert(pos, lidar.scan(without, pos, Eigen::Quaterniond::Identity()).points);
  for (const auto& c : face) EXPECT_EQ(map.occupancy(c), Occupancy::free) << c.transpose();
}

TEST(LocalMap, FarButFiniteCoordinatesAreHarmless) {
  LocalMap map(dg::params::defaults().agent.map);
  const Points pts = {{1e30f, 0, 0}, {-3e38f, 1, 2}, {1, 1, 1}};
  EXPECT_EQ(map.insert({0, 0, 1.5}, pts), CloudStatus::accepted);
  EXPECT_EQ(map.occupancy({1.05, 1.05, 1.05}), Occupancy::occupied);
  EXPECT_EQ(map.insert({1e12, -1e15, 3e20}, pts), CloudStatus::accepted);
  EXPECT_EQ(map.occupancy({1.05, 1.05, 1.05}), Occupancy::unknown);  // the window went with it
  EXPECT_EQ(map.distance({1e12, -1e15, 3e20}), map.params().max_distance);
}

TEST(LocalMap, RejectsNonFiniteAndOversizeScansWholeAndCountsThem) {
  const dg::sim::World w = scene();
  LocalMap map = scanned(w, {0, 0, 1.5}, 2);
  const auto origin = map.grid().origin;
  const double d = map.distance({1.5, 0, 1});
  Points bad(100, Eigen::Vector3f(1, 1, 1));
  bad[37].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(map.insert({5, 5, 1.5}, bad), CloudStatus::non_finite);
  EXPECT_EQ(map.insert({std::numeric_limits<double>::infinity(), 0, 0}, {}), CloudStatus::non_finite);
  EXPECT_EQ(map.insert({5, 5, 1.5}, Points(2001, Eigen::Vector3f(1, 1, 1))), CloudStatus::oversize);
  EXPECT_EQ(map.stats().non_finite, 2u);
  EXPECT_EQ(map.stats().oversize, 1u);
  EXPECT_EQ(map.stats().accepted, 2u);
  EXPECT_EQ(map.grid().origin, origin);  // not even recentred
  EXPECT_EQ(map.distance({1.5, 0, 1}), d);
}

}  // namespace
