#include "planner/safety.hpp"

#include <gtest/gtest.h>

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
  for (double t = 0; t < stop; t += 0.01)
    EXPECT_LE((brake.position(t) - s.p).norm(), (rest - s.p).norm() + 1e-12);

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
  const Clearance all = measure(ours, at(0.0), wall, {theirs}, 2.0, 0.01);
  EXPECT_NEAR(all.agents, 0.0, 0.02);
  EXPECT_NEAR(all.obstacle, 1.5, 1e-9);
  EXPECT_NEAR(all.speed, 1.0, 1e-12);
  const Clearance late = measure(ours, at(13.0), wall, {theirs}, 2.0, 0.01);
  EXPECT_NEAR(late.agents, 2.0 * 3.0 - 5.0, 1e-9) << "from t = 3 s on, the closest instant is t = 3 s";
  const Clearance ended = measure(ours, at(20.0), {}, {}, 2.0, 0.01);
  EXPECT_EQ(ended.speed, 1.0) << "an ended plan is measured at its held final state";
  EXPECT_THROW(measure(traj::Trajectory(), 0, {}, {}, 2.0, 0.01), std::invalid_argument);
  EXPECT_THROW(measure(ours, 0, {}, {}, 2.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dg::planner
