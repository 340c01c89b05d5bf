#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "sim/world.hpp"
#include "util/yaml.hpp"

namespace {

using dg::sim::Box;
using dg::sim::Cylinder;
using dg::sim::World;
using Eigen::Vector3d;

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

World random_world(std::mt19937& rng) {
  World w(Eigen::AlignedBox3d(Vector3d(-5, -5, 0), Vector3d(5, 5, 4)));
  for (int i = 0; i < 4; ++i) {
    const Vector3d c(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, 0.5, 3.5));
    const Vector3d h(uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0));
    w.add(Box{c - h, c + h});
  }
  for (int i = 0; i < 4; ++i) {
    const double z0 = uniform(rng, 0.0, 2.0);
    w.add(
        Cylinder{{uniform(rng, -3, 3), uniform(rng, -3, 3)}, uniform(rng, 0.1, 0.6), z0, z0 + uniform(rng, 0.5, 2.0)});
  }
  return w;
}

bool inside(const Box& b, const Vector3d& p) {
  return (p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all();
}
bool inside(const Cylinder& c, const Vector3d& p) {
  return (p.head<2>() - c.center).norm() <= c.radius && p.z() >= c.z0 && p.z() <= c.z1;
}

// Surface samples on a regular lattice of spacing h.
std::vector<Vector3d> surface(const Box& b, double h) {
  std::vector<Vector3d> out;
  const Vector3d e = b.max - b.min;
  const Eigen::Vector3i n = (e / h).array().ceil().cast<int>();
  for (int i = 0; i <= n.x(); ++i)
    for (int j = 0; j <= n.y(); ++j)
      for (int k = 0; k <= n.z(); ++k) {
        const bool on_face = i == 0 || j == 0 || k == 0 || i == n.x() || j == n.y() || k == n.z();
        if (on_face)
          out.push_back(b.min + e.cwiseProduct(Vector3d(double(i) / n.x(), double(j) / n.y(), double(k) / n.z())));
      }
  return out;
}
std::vector<Vector3d> surface(const Cylinder& c, double h) {
  std::vector<Vector3d> out;
  const int na = int(std::ceil(2 * M_PI * c.radius / h)), nz = int(std::ceil((c.z1 - c.z0) / h));
  const int nr = int(std::ceil(c.radius / h));
  for (int a = 0; a < na; ++a) {
    const double th = 2 * M_PI * a / na;
    for (int k = 0; k <= nz; ++k)
      out.push_back({c.center.x() + c.radius * std::cos(th), c.center.y() + c.radius * std::sin(th),
                     c.z0 + (c.z1 - c.z0) * k / nz});
    for (int r = 0; r < nr; ++r)
      for (const double z : {c.z0, c.z1})
        out.push_back(
            {c.center.x() + c.radius * r / nr * std::cos(th), c.center.y() + c.radius * r / nr * std::sin(th), z});
  }
  return out;
}

double nearest(const std::vector<Vector3d>& pts, const Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& q : pts) d = std::min(d, (q - p).norm());
  return d;
}

TEST(World, DistanceMatchesBruteForceOnRandomWorlds) {
  std::mt19937 rng(11);
  const double h = 0.02;
  int inside_checked = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const World w = random_world(rng);
    std::vector<std::vector<Vector3d>> surfaces;
    for (const auto& b : w.boxes()) surfaces.push_back(surface(b, h));
    for (const auto& c : w.cylinders()) surfaces.push_back(surface(c, h));
    for (int q = 0; q < 150; ++q) {
      const Vector3d p(uniform(rng, -4, 4), uniform(rng, -4, 4), uniform(rng, 0, 4));
      // Outside everything: nearest surface sample; inside: depth in the deepest containing obstacle.
      double outside = std::numeric_limits<double>::infinity(), depth = 0.0;
      bool in = false;
      for (std::size_t i = 0; i < surfaces.size(); ++i) {
        const double s = nearest(surfaces[i], p);
        const bool in_i =
            i < w.boxes().size() ? inside(w.boxes()[i], p) : inside(w.cylinders()[i - w.boxes().size()], p);
        outside = std::min(outside, s);
        if (in_i) depth = std::max(depth, s);
        in = in || in_i;
      }
      const double expected = in ? -depth : outside;
      inside_checked += in;
      EXPECT_NEAR(w.distance(p), expected, h) << "at " << p.transpose();
    }
  }
  EXPECT_GT(inside_checked, 0);
}

TEST(World, RaycastMatchesMarchingOnRandomWorlds) {
  std::mt19937 rng(5);
  const double step = 1e-3, max_range = 8.0;
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const World w = random_world(rng);
    const auto solid = [&](const Vector3d& p) {
      if (p.z() < w.ground_z()) return true;
      for (const auto& b : w.boxes())
        if (inside(b, p)) return true;
      for (const auto& c : w.cylinders())
        if (inside(c, p)) return true;
      return false;
    };
    for (int r = 0; r < 100; ++r) {
      Vector3d o;
      do o = Vector3d(uniform(rng, -4, 4), uniform(rng, -4, 4), uniform(rng, 0.1, 4));
      while (solid(o));
      const Vector3d d = Vector3d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized();
      std::optional<double> marched;
      for (double t = 0; t <= max_range && !marched; t += step)
        if (solid(o + t * d)) marched = t;
      const auto cast = w.raycast(o, d, max_range);
      ASSERT_EQ(cast.has_value(), marched.has_value()) << "from " << o.transpose() << " along " << d.transpose();
      if (cast) {
        EXPECT_NEAR(*cast, *marched, step + 1e-9);
        ++hits;
      } else {
        ++misses;
      }
    }
  }
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 5);
}

TEST(World, GroundIsSeenByRaysButIsNoObstacle) {
  const World w(Eigen::AlignedBox3d(Vector3d(-5, -5, 0), Vector3d(5, 5, 4)));
  EXPECT_TRUE(std::isinf(w.distance({0, 0, 0.01})));
  const auto r = w.raycast({0, 0, 1.5}, Vector3d(1, 0, -1).normalized(), 10.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 1.5 * std::sqrt(2.0), 1e-9);
  EXPECT_FALSE(w.raycast({0, 0, 1.5}, Vector3d(1, 0, -1).normalized(), 2.0));
  EXPECT_FALSE(w.raycast({0, 0, 1.5}, Vector3d(0, 0, 1), 100.0));
}

TEST(World, NonFiniteQueriesSayNothing) {
  World w(Eigen::AlignedBox3d(Vector3d(-5, -5, 0), Vector3d(5, 5, 4)));
  w.add(Box{{-1, -1, 0}, {1, 1, 2}});
  EXPECT_TRUE(std::isnan(w.distance({NAN, 0, 1})));
  EXPECT_FALSE(w.raycast({NAN, 0, 1}, {1, 0, 0}, 10.0));
  EXPECT_FALSE(w.raycast({-3, 0, 1}, {NAN, 0, 0}, 10.0));
}

TEST(World, OriginInsideAnObstacleHitsAtZero) {
  World w(Eigen::AlignedBox3d(Vector3d(-5, -5, 0), Vector3d(5, 5, 4)));
  w.add(Box{{-1, -1, 0}, {1, 1, 2}});
  EXPECT_EQ(w.raycast({0, 0, 1}, {1, 0, 0}, 10.0), 0.0);
  EXPECT_NEAR(w.distance({0, 0, 1}), -1.0, 1e-12);
}

TEST(World, GapWallFromScenarioYaml) {
  const auto y = dg::util::Yaml::parse(R"(
world:
  bounds: [[-10, -5, 0], [10, 5, 4]]
  obstacles:
    - {type: gap_wall, x: 0.0, width: 2.0, thickness: 0.4, center_y: 0.5}
    - {type: box, min: [4, -1, 0], max: [5, 1, 2]}
    - {type: cylinder, center: [-4, 2], radius: 0.3, z: [0, 4]}
)",
                                       "gap.yaml");
  const World w = World::from_yaml(y["world"]);
  EXPECT_EQ(w.boxes().size(), 3u);
  EXPECT_EQ(w.cylinders().size(), 1u);
  // Centre of the opening: 1 m to either side; the wall spans the whole height and y extent.
  EXPECT_NEAR(w.distance({0, 0.5, 2.0}), 1.0, 1e-12);
  EXPECT_NEAR(w.distance({0, -3, 2}), -0.2, 1e-12);
  const auto r = w.raycast({-3, -3, 3.9}, {1, 0, 0}, 10);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, 2.8, 1e-12);
  EXPECT_FALSE(w.raycast({-3, 0.5, 3.0}, {1, 0, 0}, 6.5));  // through the opening
  EXPECT_NEAR(w.distance({-4, 2.5, 1}), 0.2, 1e-12);
}

std::string error_of(const std::string& text) {
  try {
    World::from_yaml(dg::util::Yaml::parse(text, "s.yaml")["world"]);
  } catch (const dg::util::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(World, BadYamlNamesFileKeyAndReason) {
  const std::string head = "world:\n  bounds: [[-10, -5, 0], [10, 5, 4]]\n  obstacles:\n";
  EXPECT_EQ(error_of(head + "    - {type: box, min: [1, 1, 1], max: [0, 2, 2]}\n"),
            "s.yaml: world.obstacles[0]: box: min and max must be finite with min < max on every axis");
  EXPECT_EQ(error_of(head + "    - {type: sphere, center: [0, 0, 0]}\n"),
            "s.yaml: world.obstacles[0].type: unknown obstacle type 'sphere' (expected box, cylinder, "
            "gap_wall, forest)");
  EXPECT_NE(error_of(head + "    - {type: cylinder, center: [0, 0], radius: 0.3, z: [0, 4], radious: 1}\n")
                .find("world.obstacles[0].radious: unknown key"),
            std::string::npos);
  EXPECT_EQ(error_of(head + "    - {type: gap_wall, x: 0, width: 12, thickness: 0.4}\n"),
            "s.yaml: world.obstacles[0]: gap_wall: the opening must lie inside the world's y extent");
  EXPECT_NE(error_of("world:\n  bounds: [[0, 0, 0], [1, 1]]\n").find("world.bounds[1]: expected [x, y, z]"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    - {type: forest, seed: 1, count: 500, radius: [0.3, 0.4], "
                            "region: [[-1, -1], [1, 1]]}\n")
                .find("trees fit the region"),
            std::string::npos);
}

TEST(World, ForestIsSeededAndKeepsItsClearances) {
  dg::sim::Forest f;
  f.seed = 42;
  f.count = 30;
  f.radius_min = 0.1;
  f.radius_max = 0.3;
  f.region_min = {-8, -4};
  f.region_max = {8, 4};
  f.min_gap = 0.8;
  f.keep_clear = {{-7, 0, 1.5}, {7, 0, 1.5}};
  const Eigen::AlignedBox3d bounds(Vector3d(-10, -5, 0), Vector3d(10, 5, 4));
  World a(bounds), b(bounds), c(bounds);
  a.add(f);
  b.add(f);
  f.seed = 43;
  c.add(f);
  ASSERT_EQ(a.cylinders().size(), 30u);
  bool differs = false;
  for (std::size_t i = 0; i < 30; ++i) {
    const Cylinder& t = a.cylinders()[i];
    EXPECT_EQ(t.center, b.cylinders()[i].center);
    differs = differs || t.center != c.cylinders()[i].center;
    EXPECT_TRUE(t.center.x() >= -8 && t.center.x() <= 8 && t.center.y() >= -4 && t.center.y() <= 4);
    EXPECT_TRUE(t.radius >= 0.1 && t.radius <= 0.3);
    EXPECT_EQ(t.z0, 0.0);
    EXPECT_EQ(t.z1, 4.0);
    for (const auto& k : f.keep_clear) EXPECT_GE((t.center - k.head<2>()).norm() - t.radius, k.z());
    for (std::size_t j = 0; j < i; ++j) {
      const Cylinder& u = a.cylinders()[j];
      EXPECT_GE((t.center - u.center).norm() - t.radius - u.radius, 0.8);
    }
  }
  EXPECT_TRUE(differs);
  // The start and goal are clear by construction.
  EXPECT_GE(a.distance({-7, 0, 1.5}), 1.5 - 1e-9);
}

}  // namespace
