#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "params/params.hpp"
#include "sim/lidar.hpp"

namespace {

using dg::sim::Lidar;
using dg::sim::LidarParams;
using dg::sim::World;
using Eigen::Vector3d;

World room() {
  World w(Eigen::AlignedBox3d(Vector3d(-10, -10, 0), Vector3d(10, 10, 4)));
  w.add(dg::sim::Box{{3, -4, 0}, {3.5, 4, 4}});
  w.add(dg::sim::Cylinder{{-2, 2}, 0.4, 0, 4});
  return w;
}

double elevation_deg(const Vector3d& d) { return std::asin(d.normalized().z()) * 180.0 / M_PI; }

TEST(Lidar, NoiselessPointsLieOnSurfacesWithinTheField) {
  LidarParams p = dg::params::defaults().lidar;
  p.range_noise = 0.0;
  Lidar lidar(p);
  const World w = room();
  const Vector3d pos(0, 0, 1.5);
  const auto scan = lidar.scan(w, pos, Eigen::Quaterniond::Identity());
  EXPECT_EQ(scan.origin, pos);
  ASSERT_GT(scan.points.size(), 1000u);  // rays down see the ground, some up the wall
  EXPECT_LE(scan.points.size(), std::size_t(p.rays));
  double lowest = 90, highest = -90;
  for (const auto& q : scan.points) {
    const Vector3d x = q.cast<double>(), d = x - pos;
    const bool on_ground = std::abs(x.z() - w.ground_z()) < 1e-5;
    EXPECT_TRUE(on_ground || std::abs(w.distance(x)) < 1e-5) << x.transpose();
    EXPECT_GE(d.norm(), p.min_range);
    EXPECT_LE(d.norm(), p.max_range + 1e-5);
    lowest = std::min(lowest, elevation_deg(d));
    highest = std::max(highest, elevation_deg(d));
  }
  EXPECT_GE(lowest, -30.0 - 1e-3);
  EXPECT_LE(highest, 30.0 + 1e-3);
  EXPECT_LT(lowest, -29.0);  // the band is used to its edges
  EXPECT_GT(highest, 29.0);
}

TEST(Lidar, RangeNoiseHasTheConfiguredSpread) {
  LidarParams p = dg::params::defaults().lidar;
  p.range_noise = 0.05;
  Lidar lidar(p);
  const World w = room();
  const Vector3d pos(0, 0, 1.5);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int s = 0; s < 3; ++s)
    for (const auto& q : lidar.scan(w, pos, Eigen::Quaterniond::Identity()).points) {
      const Vector3d d = q.cast<double>() - pos;
      const auto truth = w.raycast(pos, d.normalized(), 100.0);
      ASSERT_TRUE(truth);
      const double e = d.norm() - *truth;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(sd, 0.05, 0.005);
}

TEST(Lidar, PatternIsNonRepetitiveSoCoverageGrows) {
  LidarParams p = dg::params::defaults().lidar;
  p.range_noise = 0.0;
  Lidar lidar(p);
  const World w = room();
  // Distinct 5 cm cells of the wall face x = 3 hit after one scan and after ten.
  std::set<std::tuple<int, int>> cells;
  std::size_t after_one = 0;
  for (int s = 0; s < 10; ++s) {
    for (const auto& q : lidar.scan(w, {0, 0, 1.5}, Eigen::Quaterniond::Identity()).points)
      if (std::abs(q.x() - 3.0f) < 1e-4f) cells.emplace(int(std::floor(q.y() / 0.05)), int(std::floor(q.z() / 0.05)));
    if (s == 0) after_one = cells.size();
  }
  EXPECT_GT(after_one, 50u);
  EXPECT_GT(cells.size(), 8 * after_one);
}

TEST(Lidar, FieldFollowsTheAttitude) {
  LidarParams p = dg::params::defaults().lidar;
  p.range_noise = 0.0;
  p.elevation_min_deg = -5;
  p.elevation_max_deg = 5;
  Lidar lidar(p);
  const World w = room();
  // Rolled 90° about x: the thin band now sweeps the vertical plane y = 0.
  const Eigen::Quaterniond roll(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()));
  const Vector3d pos(0, 0, 1.5);
  const auto scan = lidar.scan(w, pos, roll);
  ASSERT_GT(scan.points.size(), 100u);
  for (const auto& q : scan.points) {
    const Vector3d d = q.cast<double>() - pos;
    EXPECT_LE(std::abs(d.normalized().y()), std::sin(5.0 * M_PI / 180.0) + 1e-6);
  }
}

TEST(Lidar, RejectsBadParameters) {
  LidarParams p = dg::params::defaults().lidar;
  p.rays = 0;
  EXPECT_THROW(Lidar{p}, std::invalid_argument);
  p = dg::params::defaults().lidar;
  p.max_range = p.min_range;
  EXPECT_THROW(Lidar{p}, std::invalid_argument);
  p = dg::params::defaults().lidar;
  p.elevation_min_deg = 10;
  p.elevation_max_deg = 0;
  EXPECT_THROW(Lidar{p}, std::invalid_argument);
  p = dg::params::defaults().lidar;
  p.range_noise = std::nan("");
  EXPECT_THROW(Lidar{p}, std::invalid_argument);
  Lidar lidar{dg::params::defaults().lidar};
  EXPECT_THROW(lidar.scan(room(), {0, NAN, 1}, Eigen::Quaterniond::Identity()), std::invalid_argument);
  EXPECT_THROW(lidar.scan(room(), {0, 0, 1}, Eigen::Quaterniond(0, 0, 0, 0)), std::invalid_argument);
}

}  // namespace
