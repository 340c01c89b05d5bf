#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>

#include "safety/filter.hpp"

using dg::safety::Filtered;
using dg::safety::FilterParams;
using dg::safety::Mover;
using Eigen::Vector3d;

namespace {

constexpr double kRa = 0.2;      // m, the drones' radius
constexpr double kError = 0.05;  // m, the localisation budget the distances allow for

FilterParams params() { return {2 * kRa + 2 * kError, kRa + kError, 5.0, 2.0, 0.0, 3.0, 16}; }

// A multirotor's position loop (omega 4 rad/s, zeta 0.9) tracking p_ref + t v_ref.
struct Drone {
  Mover x;
  Vector3d p_ref, v_ref;
  Vector3d command(double t) const {
    const double w = 4.0, z = 0.9;
    return w * w * (p_ref + t * v_ref - x.p) + 2 * z * w * (v_ref - x.v);
  }
  void step(const Vector3d& a, double h) {
    x.v += h * a;
    x.p += h * x.v;
  }
};

// Two drones whose plans run through each other, never replanned (late), each filtering on the other's
// estimate off by `bias` (within the budget). Returns the least distance between them.
double head_on(bool filtered, const Vector3d& bias) {
  Drone a{{{-3, 0.03, 2}, {2, 0, 0}}, {-3, 0.03, 2}, {2, 0, 0}};
  Drone b{{{3, -0.03, 2}, {-2, 0, 0}}, {3, -0.03, 2}, {-2, 0, 0}};
  double least = std::numeric_limits<double>::infinity();
  const double h = 0.002;
  for (double t = 0; t < 4; t += h) {
    Vector3d ua = a.command(t), ub = b.command(t);
    if (filtered) {
      ua = dg::safety::filter(a.x, ua, {{b.x.p + bias, b.x.v}}, {}, params()).a;
      ub = dg::safety::filter(b.x, ub, {{a.x.p - bias, a.x.v}}, {}, params()).a;
    }
    a.step(ua, h);
    b.step(ub, h);
    least = std::min(least, (a.x.p - b.x.p).norm());
  }
  return least;
}

// The guards of one process: each hears the others' odometry but not its own drone's, a drone gone
// on command is avoided no more, and what the gone drone's guard did still counts.
TEST(GuardSet, EachHearsTheOthersAndTheGoneStillCount) {
  dg::safety::GuardSet guards(params());
  dg::safety::Guard& a = guards.add(1);
  guards.add(2);
  const Mover self{{0, 0, 2}, {0, 0, 0}};
  guards.on_odometry(1, self, 0);  // its own: not a threat to itself
  EXPECT_EQ(a(self, Vector3d::Zero(), 0), Vector3d::Zero());
  guards.on_odometry(2, {{0.3, 0, 2}, {0, 0, 0}}, 0);  // within D of drone 1
  EXPECT_LT(a(self, Vector3d::Zero(), 0).x(), 0.0);
  guards.remove(2);
  EXPECT_EQ(a(self, Vector3d::Zero(), 0), Vector3d::Zero());
  EXPECT_EQ(&guards.add(1), &a) << "a drone flying keeps its guard";
  guards.remove(1);
  EXPECT_EQ(guards.stats().calls, 3);
  EXPECT_EQ(guards.stats().activations, 1);
}

}  // namespace

TEST(SafetyFilter, KeepsTwoDronesFlyingHeadOnWithLatePlansApart) {
  ASSERT_LT(head_on(false, Vector3d::Zero()), 2 * kRa);  // without it they collide
  EXPECT_GE(head_on(true, Vector3d::Zero()), 2 * kRa);
  // Each sees the other up to the budget off, toward it.
  EXPECT_GE(head_on(true, Vector3d(-kError, 0, 0)), 2 * kRa);
  EXPECT_GE(head_on(true, Vector3d(0, kError, 0)), 2 * kRa);
}

TEST(SafetyFilter, DoesNothingWhenNothingIsClose) {
  const Mover self{{0, 0, 2}, {2, 0, 0}};
  const Vector3d commanded(0.3, -0.2, 0.1);
  // Out of range; and near but moving apart fast enough.
  const std::vector<Mover> neighbours{{{0, 5, 2}, {0, -2, 0}}, {{-1, 0, 2}, {-1, 0, 0}}};
  const std::vector<Vector3d> points{{4, 0, 2}, {0, 0, -2}};
  const Filtered f = dg::safety::filter(self, commanded, neighbours, points, params());
  EXPECT_EQ(f.a, commanded);
  EXPECT_EQ(f.correction, 0.0);
}

// A drone whose plan runs through a wall 2 m ahead (a map that missed it): its scan stops it.
TEST(SafetyFilter, StopsADroneFlyingAtAWallItsPlanIgnores) {
  std::vector<Vector3d> wall;
  for (double y = -3; y <= 3; y += 0.1)
    for (double z = 0; z <= 4; z += 0.1) wall.emplace_back(2, y, z);
  Drone d{{{0, 0, 2}, {2, 0, 0}}, {0, 0, 2}, {2, 0, 0}};
  double least = std::numeric_limits<double>::infinity();
  for (double t = 0, h = 0.002; t < 4; t += h) {
    d.step(dg::safety::filter(d.x, d.command(t), {}, wall, params()).a, h);
    least = std::min(least, 2 - d.x.p.x());
  }
  EXPECT_GE(least, kRa);
}

// A neighbour that keeps no plan at all and flies straight at a hovering drone.
TEST(SafetyFilter, GivesWayToANeighbourThatDoesNotFilter) {
  Drone d{{{0, 0, 2}, {0, 0, 0}}, {0, 0, 2}, {0, 0, 0}};
  Mover rogue{{-4, 0.1, 2}, {1.5, 0, 0}};
  double least = std::numeric_limits<double>::infinity();
  for (double t = 0, h = 0.002; t < 5; t += h) {
    d.step(dg::safety::filter(d.x, d.command(t), {rogue}, {}, params()).a, h);
    rogue.p += h * rogue.v;
    least = std::min(least, (d.x.p - rogue.p).norm());
  }
  EXPECT_GE(least, 2 * kRa);
}

TEST(SafetyFilter, RefusesParamsThatCannotHold) {
  FilterParams p = params();
  p.gamma = 0;
  EXPECT_THROW(dg::safety::filter({}, Vector3d::Zero(), {}, {}, p), std::invalid_argument);
  p = params();
  p.brake_accel = std::nan("");
  EXPECT_THROW(dg::safety::filter({}, Vector3d::Zero(), {}, {}, p), std::invalid_argument);
}

TEST(FilterStats, CountsTheCallsThatChangedTheCommand) {
  dg::safety::FilterStats s;
  s.add({Vector3d::Zero(), 0.0});
  s.add({Vector3d::Zero(), 1.5});
  s.add({Vector3d::Zero(), 0.5});
  EXPECT_EQ(s.calls, 3);
  EXPECT_EQ(s.activations, 2);
  EXPECT_EQ(s.max_correction, 1.5);
}

// The guard carries a neighbour heard 0.1 s ago along its velocity: where it is now, not where it was.
TEST(Guard, CarriesANeighbourAlongItsVelocityToTheTimeAsked) {
  dg::safety::Neighbourhood heard(4.0);
  dg::safety::Guard guard(params(), heard, 1);
  const Mover self{{0, 0, 2}, {0, 0, 0}};
  // Heard at 1.0 m, closing at 2 m/s: at 1.1 s it is at 0.8 m, already under D + braking room.
  heard.heard(7, {{1.0, 0, 2}, {-2, 0, 0}}, 1'000'000'000);
  const Vector3d a = guard(self, Vector3d::Zero(), 1'000'000'000);
  const Vector3d later = guard(self, Vector3d::Zero(), 1'100'000'000);
  EXPECT_LT(later.x(), a.x());  // pushed away harder
  EXPECT_EQ(guard.stats().calls, 2);
  heard.forget(7);
  EXPECT_EQ(guard(self, Vector3d::Zero(), 1'100'000'000), Vector3d::Zero());
}

// The cells find exactly the drones a scan of all of them would, in id order, as the swarm moves.
TEST(Neighbourhood, FindsWhatAScanOfEveryDroneFindsAsTheDronesMove) {
  constexpr double kReach = 4.0;
  dg::safety::Neighbourhood heard(kReach);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> place(-20.0, 20.0);
  std::map<int, Mover> truth;
  std::vector<std::pair<int, Mover>> found;
  for (int round = 0; round < 50; ++round) {
    for (int k = 0; k < 100; ++k) {  // some heard anew, some moved, some forgotten
      const int id = static_cast<int>(rng() % 300);
      if (rng() % 10 == 0) {
        heard.forget(id);
        truth.erase(id);
        continue;
      }
      Mover m{{place(rng), place(rng), 0.1 * place(rng)}, {1.0, 0.0, 0.0}};
      if (k % 4 == 0) m.p.x() = kReach * std::round(m.p.x() / kReach);  // on a cell's face
      heard.heard(id, m, round);
      truth[id] = m;
    }
    heard.heard(0, {{std::nan(""), 0, 0}, {0, 0, 0}}, round + 1);  // not finite: not heard
    Eigen::Vector3d p(place(rng), place(rng), 0.0);
    if (round % 2 == 0) p.y() = kReach * std::round(p.y() / kReach) - 1e-12;  // just short of a face
    heard.near(5, p, round, 0.0, found);
    std::vector<std::pair<int, Mover>> expected;
    for (const auto& [id, m] : truth)
      if (id != 5 && (m.p - p).norm() <= kReach) expected.emplace_back(id, m);
    ASSERT_EQ(found.size(), expected.size()) << "round " << round;
    for (std::size_t i = 0; i < found.size(); ++i) {
      EXPECT_EQ(found[i].first, expected[i].first);
      EXPECT_EQ(found[i].second.p, expected[i].second.p);
    }
  }
}
