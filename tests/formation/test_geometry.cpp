#include <gtest/gtest.h>

#include <random>

#include "checks.hpp"
#include "formation/geometry.hpp"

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

}  // namespace
}  // namespace dg::formation
