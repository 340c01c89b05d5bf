#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "checks.hpp"
#include "formation/geometry.hpp"
#include "limits/limits.hpp"

namespace dg::formation {
namespace {

using Eigen::Vector2d;

Ring box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

void expect_rejected(const Region& r, const std::string& reason) {
  try {
    validate(r);
    ADD_FAILURE() << "accepted, expected: " << reason;
  } catch (const FormationError& e) {
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
  }
}

TEST(Geometry, AreaIsOrientationFreeAndSubtractsHoles) {
  Ring ccw = box(0, 0, 4, 2), cw(ccw.rbegin(), ccw.rend());
  EXPECT_DOUBLE_EQ(signed_area(ccw), 8);
  EXPECT_DOUBLE_EQ(signed_area(cw), -8);
  EXPECT_DOUBLE_EQ(area(Region{cw, {box(1, 0.5, 2, 1.5)}}), 7);
}

TEST(Geometry, ContainsExcludesHoles) {
  const Region r{box(0, 0, 4, 4), {box(1, 1, 3, 3)}};
  EXPECT_TRUE(contains(r, {0.5, 0.5}));
  EXPECT_FALSE(contains(r, {2, 2}));
  EXPECT_FALSE(contains(r, {5, 2}));
  EXPECT_NEAR(boundary_distance(r, {2, 2}), 1.0, 1e-15);
  EXPECT_NEAR(boundary_distance(r, {0.5, 2}), 0.5, 1e-15);
}

TEST(Geometry, AcceptsNonConvexWithHoles) {
  const Ring l{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  EXPECT_NO_THROW(validate(Region{l, {}}));
  EXPECT_NO_THROW(validate(Region{box(0, 0, 10, 10), {box(1, 1, 2, 2), box(5, 5, 7, 6)}}));
}

TEST(Geometry, RejectsBadPolygonsWithAReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(Region{{{0, 0}, {1, 0}}, {}}, "at least 3 vertices");
  expect_rejected(Region{{{0, 0}, {1, nan}, {1, 1}}, {}}, "not finite");
  expect_rejected(Region{{{0, 0}, {1, 0}, {1, 0}, {1, 1}}, {}}, "repeats");
  expect_rejected(Region{{{0, 0}, {1, 1}, {2, 2}}, {}}, "zero area");
  expect_rejected(Region{{{0, 0}, {2, 2}, {2, 0}, {0, 2}}, {}}, "self-intersecting");  // bow tie
  // A vertex touching a non-adjacent edge, and an edge folding back onto the previous one.
  expect_rejected(Region{{{0, 0}, {4, 0}, {4, 4}, {2, 0.0}, {0, 4}}, {}}, "self-intersecting");
  expect_rejected(Region{{{0, 0}, {4, 0}, {2, 0}, {2, 3}}, {}}, "self-intersecting");
  expect_rejected(Region{box(0, 0, 4, 4), {box(3, 3, 5, 5)}}, "intersect");
  expect_rejected(Region{box(0, 0, 4, 4), {box(5, 5, 6, 6)}}, "outside the outer ring");
  expect_rejected(Region{box(0, 0, 10, 10), {box(1, 1, 8, 8), box(2, 2, 3, 3)}}, "inside hole");
}

TEST(Geometry, LatticePointsAreInsideWithMarginAndSymmetric) {
  const Region r{{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}}, {box(0.25, 2, 0.75, 3)}};
  const double h = 0.05, margin = 1e-3;
  const auto points = lattice_points(r, h, 0.5, margin);
  EXPECT_NEAR(points.size() * h * h, area(r), 0.05 * area(r));
  for (const Vector2d& p : points) {
    EXPECT_TRUE(test::inside_region(r, p)) << p.transpose();
    EXPECT_GE(boundary_distance(r, p), margin);
  }
  // The lattice is centred on the bounding box: a symmetric shape gets a symmetric point set.
  const auto sym = lattice_points(Region{box(-1, -2, 1, 2), {}}, 0.3, 0.0, 1e-9);
  for (const Vector2d& p : sym) {
    bool mirrored = false;
    for (const Vector2d& q : sym) mirrored = mirrored || (q + p).norm() < 1e-12;
    EXPECT_TRUE(mirrored) << p.transpose();
  }
  EXPECT_TRUE(std::any_of(sym.begin(), sym.end(), [](const Vector2d& p) { return p.norm() < 1e-12; }));
}

TEST(Geometry, MinEnclosingCircleMatchesBruteForce) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector2d> pts(3 + trial);
    for (auto& p : pts) p = {g(rng), 3 * g(rng)};
    const Circle c = min_enclosing_circle(pts);
    // The smallest circle is spanned by 2 or 3 of the points: try them all.
    double best = std::numeric_limits<double>::infinity();
    auto covers = [&](const Vector2d& o, double r) {
      for (const auto& p : pts)
        if ((p - o).norm() > r * (1 + 1e-9)) return false;
      return true;
    };
    for (std::size_t a = 0; a < pts.size(); ++a)
      for (std::size_t b = a + 1; b < pts.size(); ++b) {
        const Vector2d o = 0.5 * (pts[a] + pts[b]);
        if (covers(o, (pts[a] - o).norm())) best = std::min(best, (pts[a] - o).norm());
        for (std::size_t k = b + 1; k < pts.size(); ++k) {
          const Vector2d u = pts[b] - pts[a], w = pts[k] - pts[a];
          const double d = 2 * (u.x() * w.y() - u.y() * w.x());
          if (std::abs(d) < 1e-12) continue;
          const Vector2d oc = pts[a] + Vector2d(w.y() * u.squaredNorm() - u.y() * w.squaredNorm(),
                                                u.x() * w.squaredNorm() - w.x() * u.squaredNorm()) /
                                           d;
          if (covers(oc, (pts[a] - oc).norm())) best = std::min(best, (pts[a] - oc).norm());
        }
      }
    EXPECT_NEAR(c.radius, best, 1e-9 * best);
    EXPECT_TRUE(covers(c.centre, c.radius));
  }
  EXPECT_THROW(min_enclosing_circle({}), FormationError);
}

// validate()'s rule by brute force over every pair of edges: edges of one ring that share a vertex
// may meet there only, any other two not at all (touching counts).
bool meets_by_brute_force(const Region& region) {
  struct Edge {
    std::size_t ring, index, size;
    Vector2d a, b;
  };
  std::vector<Edge> edges;
  std::vector<const Ring*> rings{&region.outer};
  for (const Ring& h : region.holes) rings.push_back(&h);
  for (std::size_t r = 0; r < rings.size(); ++r)
    for (std::size_t i = 0; i < rings[r]->size(); ++i)
      edges.push_back({r, i, rings[r]->size(), (*rings[r])[i], (*rings[r])[(i + 1) % rings[r]->size()]});
  const auto cross = [](const Vector2d& u, const Vector2d& w) { return u.x() * w.y() - u.y() * w.x(); };
  const auto side = [&](const Vector2d& a, const Vector2d& b, const Vector2d& c) {
    const double v = cross(b - a, c - a);
    return (v > 0) - (v < 0);
  };
  const auto in_box = [](const Vector2d& a, const Vector2d& b, const Vector2d& p) {
    return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
           p.y() <= std::max(a.y(), b.y());
  };
  for (std::size_t e = 0; e < edges.size(); ++e)
    for (std::size_t f = e + 1; f < edges.size(); ++f) {
      const Edge &p = edges[e], &q = edges[f];
      const bool next = p.ring == q.ring && q.index == (p.index + 1) % p.size;
      const bool prev = p.ring == q.ring && p.index == (q.index + 1) % p.size;
      if (next || prev) {
        const Vector2d o = next ? p.b : p.a, u = (next ? p.a : p.b) - o, w = (next ? q.b : q.a) - o;
        if (cross(u, w) == 0 && u.dot(w) > 0) return true;
        continue;
      }
      const int s1 = side(p.a, p.b, q.a), s2 = side(p.a, p.b, q.b), s3 = side(q.a, q.b, p.a), s4 = side(q.a, q.b, p.b);
      if ((s1 != s2 && s3 != s4) || (s1 == 0 && in_box(p.a, p.b, q.a)) || (s2 == 0 && in_box(p.a, p.b, q.b)) ||
          (s3 == 0 && in_box(q.a, q.b, p.a)) || (s4 == 0 && in_box(q.a, q.b, p.b)))
        return true;
    }
  return false;
}

// What validate() says of a region: "meets" (rings cross or touch), "other" (a problem of one ring
// found before the crossing test: a repeated vertex, zero area) or "clear" (valid, or a problem
// found after it, such as a hole outside the outer ring).
std::string verdict(const Region& region) {
  try {
    validate(region);
  } catch (const FormationError& e) {
    const std::string what = e.what();
    if (what.find("intersect") != std::string::npos) return "meets";
    if (what.find("repeats") != std::string::npos || what.find("zero area") != std::string::npos) return "other";
  }
  return "clear";
}

Ring random_ring(std::mt19937& rng, int grid, int max_vertices) {
  std::uniform_int_distribution<int> coordinate(0, grid), count(3, max_vertices);
  Ring ring(static_cast<std::size_t>(count(rng)));
  for (auto& p : ring) p = Vector2d(coordinate(rng), coordinate(rng));
  return ring;
}

// Small integer coordinates make touching, collinear and shared-vertex cases common, and keep every
// orientation test exact.
TEST(Geometry, CrossingTestMatchesBruteForceOnRandomPolygons) {
  std::mt19937 rng(7);
  int meets = 0, simple = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    Region region{random_ring(rng, 6, 9), {}};
    if (trial % 2) region.holes.push_back(random_ring(rng, 6, 5));
    if (trial % 4 == 3) region.holes.push_back(random_ring(rng, 6, 4));
    const std::string said = verdict(region);
    if (said == "other") continue;
    const bool brute = meets_by_brute_force(region);
    ASSERT_EQ(said == "meets", brute) << "trial " << trial << ": validate says " << said;
    (brute ? meets : simple) += 1;
  }
  EXPECT_GT(meets, 5000);
  EXPECT_GT(simple, 1000);
}

// Star-shaped rings (vertices sorted by angle: simple) with two vertices swapped now and then.
TEST(Geometry, CrossingTestMatchesBruteForceOnRandomFloatPolygons) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), radius(0.2, 1.0);
  std::uniform_int_distribution<int> count(3, 60);
  int meets = 0, simple = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<double> angles(static_cast<std::size_t>(count(rng)));
    for (double& a : angles) a = angle(rng);
    std::sort(angles.begin(), angles.end());
    Ring ring;
    for (double a : angles) ring.push_back(radius(rng) * Vector2d(std::cos(a), std::sin(a)));
    if (trial % 2) std::swap(ring[0], ring[ring.size() / 2]);
    const std::string said = verdict(Region{ring, {}});
    if (said == "other") continue;
    const bool brute = meets_by_brute_force(Region{ring, {}});
    ASSERT_EQ(said == "meets", brute) << "trial " << trial;
    (brute ? meets : simple) += 1;
  }
  EXPECT_GT(meets, 1000);
  EXPECT_GT(simple, 1000);
}

Ring circle(Vector2d c, double r, int n) {
  Ring ring;
  for (int k = 0; k < n; ++k) ring.push_back(c + r * Vector2d(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n)));
  return ring;
}

// The largest region the limits allow: an outer ring and 16 holes of 1024 vertices each (17 408
// edges, 1.5e8 pairs by brute force). Loose bound, to catch a return to testing every pair.
TEST(Geometry, TheLargestRegionAllowedIsCheckedQuickly) {
  Region region{circle({0, 0}, 100, limits::kMaxVertices), {}};
  for (int h = 0; h < limits::kMaxHoles; ++h)
    region.holes.push_back(circle({-60 + 40 * (h % 4), -60 + 40 * (h / 4)}, 15, limits::kMaxVertices));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NO_THROW(validate(region));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("validate: %zu edges in %.1f ms\n", (region.holes.size() + 1) * region.outer.size(), ms);
  EXPECT_LT(ms, 500.0);
}

TEST(Geometry, RefusesRingsBeyondTheLimits) {
  expect_rejected(Region{circle({0, 0}, 1, limits::kMaxVertices + 1), {}},
                  "1025 vertices, more than the limit of 1024");
  Region many{box(0, 0, 100, 10), {}};
  for (int h = 0; h <= limits::kMaxHoles; ++h) many.holes.push_back(box(1 + 5 * h, 1, 3 + 5 * h, 3));
  expect_rejected(many, "17 holes, more than the limit of 16");
  expect_rejected(Region{{{0, 0}, {2e6, 0}, {0, 1}}, {}}, "vertex 1.x = 2000000 shape units is outside ±1000000");
  expect_rejected(Region{box(0, 0, 1, 1e-9), {}}, "a sliver");
  EXPECT_NO_THROW(validate(Region{box(0, 0, 1, 1e-3), {}}));  // 1000 : 1 is a shape still
}

}  // namespace
}  // namespace dg::formation
