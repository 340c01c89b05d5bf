#include "planner/safety.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "support.hpp"

namespace dg::planner {
namespace {

using test::at;

TEST(BrakeTrajectory, StopsAlongVelocityAtAmaxAndHolds) {
  const State s{Eigen::Vector3d(1, 2, 1), Eigen::Vector3d(1.2, -1.6, 0), Eigen::Vector3d(0.5, 0, 0)};
  const double a_max = 4.0;
  const traj::Trajectory brake = brake_trajectory(s, a_max, at(1.0));
  EXPECT_EQ(brake.t0_ns(), at(1.0));
  EXPECT_TRUE(brake.position(0.0).isApprox(s.p));
  EXPECT_TRUE(brake.velocity(0.0).isApprox(s.v));
  const double stop = 2.0 / a_max;  // |v| / a_max
  const Eigen::Vector3d rest = s.p + s.v * (0.5 * stop);
  for (double t : {stop + 1e-9, stop + 0.3, brake.duration(), brake.duration() + 5.0}) {
    EXPECT_LE((brake.position(t) - rest).norm(), 1e-12) << t;
    EXPECT_LE(brake.velocity(t).norm(), 1e-12) << t;
    EXPECT_LE(brake.acceleration(t).norm(), 1e-12) << t;
  }
  const Clearance c = measure(brake, at(0.0), {}, {}, 2.0, 0.01);
  EXPECT_LE(c.accel, a_max + 1e-12);
  EXPECT_NEAR(c.speed, 2.0, 1e-12);
  // The path stays on the ray of the velocity: no overshoot past the stop point.
  for (double t = 0; t < stop; t += 0.01) EXPECT_LE((brake.position(t) - s.p).norm(), (rest - s.p).norm() + 1e-12);

  const traj::Trajectory hover = brake_trajectory(State{s.p, {0, 0, 0}, {0, 0, 0}}, a_max, 0);
  EXPECT_EQ(hover.pieces(), 1);
  EXPECT_TRUE(hover.position(0.7).isApprox(s.p));
  EXPECT_THROW(brake_trajectory(State{Eigen::Vector3d::Constant(NAN), {}, {}}, a_max, 0), std::invalid_argument);
  EXPECT_THROW(brake_trajectory(s, 0.0, 0), std::invalid_argument);
}

// measure() finds the worst instant: the obstacle distance at the closest pass, the agent distance at
// the same absolute time (not the closest points of the two paths), and only from from_ns on.
TEST(Measure, WorstObstacleAndAgentDistanceAtTheSameTimes) {
  // Ours: x = t for 4 s from 10 s; theirs starts 0.5 s later at x = 4.5 heading back, so at our
  // local time t it is at 5 - t: the two meet at t = 2.5 s, although their paths overlap everywhere.
  auto line = [](std::int64_t t0, double x0, double vx, double duration) {
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
    c(0, 0) = x0;
    c(1, 0) = vx;
    c(0, 2) = 1.0;
    return traj::Trajectory(t0, Eigen::VectorXd::Constant(1, duration), c);
  };
  const traj::Trajectory ours = line(at(10.0), 0.0, 1.0, 4.0);
  const traj::Trajectory theirs = line(at(10.5), 4.5, -1.0, 4.0);
  const DistanceFunction wall = test::boxes({{Eigen::Vector3d(3.0, 2.0, 1.0), Eigen::Vector3d(0.5, 0.5, 5.0)}});
  const Clearance all = measure(ours, at(0.0), wall, {&theirs}, 2.0, 0.01);
  EXPECT_NEAR(all.agents, 0.0, 0.02);
  EXPECT_NEAR(all.obstacle, 1.5, 1e-9);
  EXPECT_NEAR(all.speed, 1.0, 1e-12);
  const Clearance late = measure(ours, at(13.0), wall, {&theirs}, 2.0, 0.01);
  EXPECT_NEAR(late.agents, 2.0 * 3.0 - 5.0, 1e-9) << "from t = 3 s on, the closest instant is t = 3 s";
  const Clearance ended = measure(ours, at(20.0), {}, {}, 2.0, 0.01);
  EXPECT_EQ(ended.speed, 1.0) << "an ended plan is measured at its held final state";
  EXPECT_THROW(measure(traj::Trajectory(), 0, {}, {}, 2.0, 0.01), std::invalid_argument);
  EXPECT_THROW(measure(ours, 0, {}, {}, 2.0, 0.0), std::invalid_argument);
}

// The shortcuts of measure() and of the conflict checks must never change their answers: on random
// pairs of 5-piece quintic plans passing near each other at random times, continuous or (as a bad
// received plan could be) not, measure() finds the brute-force minimum over the whole plan and over
// a 1 s window, closer_than agrees with it at every threshold, including those within a sample of the
// true minimum, and time_to_conflict finds the first sample below each threshold.
TEST(CloserThan, MeasureAndCloserThanMatchBruteForceOnRandomPlans) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  bool continuous = false;
  const auto random_plan = [&](std::int64_t t0) {
    Eigen::VectorXd durations = (Eigen::VectorXd::Random(5).array() * 0.2 + 0.6).matrix();
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6 * 5, 3);
    for (int i = 0; i < 5; ++i) {
      c.row(6 * i) = continuous && i > 0
                         ? (c.middleRows<6>(6 * (i - 1)).transpose() * traj::basis(durations(i - 1), 0)).transpose()
                         : Eigen::RowVector3d(u(rng), u(rng), 2.0 + 0.3 * u(rng));
      c.row(6 * i + 1) = 2.0 * Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng)).transpose();
      c.row(6 * i + 2) = Eigen::Vector3d(u(rng), u(rng), u(rng)).transpose();
    }
    return traj::Trajectory(t0, durations, c);
  };
  int conflicts = 0, checks = 0;
  for (int pair = 0; pair < 400; ++pair) {
    continuous = pair % 2 == 0;
    const traj::Trajectory a = random_plan(at(10.0)), b = random_plan(at(10.0 + 0.5 * u(rng)));
    const std::int64_t from = at(10.0 + u(rng));
    // By brute force over the samples of measure(): every 0.01 s from `from` to a's end, and the end.
    const double begin = std::clamp(a.local_time(from), 0.0, a.duration());
    std::vector<std::pair<double, double>> samples;  // (seconds from begin, distance)
    for (int k = 0; k <= int(std::ceil((a.duration() - begin) / 0.01)); ++k) {
      const double t = std::min(begin + k * 0.01, a.duration());
      samples.emplace_back(t - begin, swarm_distance(a.position(t) - motion(b, b.local_time(a.t0_ns()) + t).p, 2.0));
    }
    double closest = std::numeric_limits<double>::infinity(), closest_1s = closest;
    for (const auto& [t, d] : samples) closest = std::min(closest, d);
    const double end_1s = std::min(a.duration(), begin + 1.0);  // the window's samples, and its end
    for (int k = 0; k <= int(std::ceil((end_1s - begin) / 0.01)); ++k) {
      const double t = std::min(begin + k * 0.01, end_1s);
      closest_1s = std::min(closest_1s, swarm_distance(a.position(t) - motion(b, b.local_time(a.t0_ns()) + t).p, 2.0));
    }
    EXPECT_EQ(measure(a, from, {}, {&b}, 2.0, 0.01).agents, closest) << "pair " << pair;
    EXPECT_EQ(measure(a, from, {}, {&b}, 2.0, 0.01, 1.0).agents, closest_1s) << "pair " << pair;
    for (const double threshold : {0.2, 0.4, 0.8, 1.6, closest, std::nextafter(closest, 10.0)}) {
      const bool expected = closest < threshold;
      EXPECT_EQ(closer_than(a, from, b, threshold, 2.0, 0.01), expected)
          << "pair " << pair << ", threshold " << threshold;
      const auto first =
          std::find_if(samples.begin(), samples.end(), [&](const auto& s) { return s.second < threshold; });
      EXPECT_EQ(time_to_conflict(a, from, {&b}, threshold, 2.0, 0.01),
                first == samples.end() ? std::numeric_limits<double>::infinity() : first->first)
          << "pair " << pair << ", threshold " << threshold;
      conflicts += expected;
      ++checks;
    }
  }
  EXPECT_GT(conflicts, checks / 10) << "the pairs do come close";
  EXPECT_LT(conflicts, checks * 9 / 10) << "and stay apart too";
  EXPECT_FALSE(closer_than(random_plan(at(10.0)), at(10.0), traj::Trajectory(), 1.0, 2.0, 0.01));
}

}  // namespace
}  // namespace dg::planner
