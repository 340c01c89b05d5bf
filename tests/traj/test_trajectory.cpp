#include "traj/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support.hpp"
#include "traj/minco.hpp"

namespace dg::traj {
namespace {

// Two pieces in 2-D: piece 0 (T = 1): x = 1 + 2s + 3s^2, y = s^5; piece 1 (T = 2): x = 6 - s^3, y = 1 + 5s.
Trajectory hand_made(std::int64_t t0_ns) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(12, 2);
  c(0, 0) = 1, c(1, 0) = 2, c(2, 0) = 3, c(5, 1) = 1;
  c(6, 0) = 6, c(9, 0) = -1, c(6, 1) = 1, c(7, 1) = 5;
  return Trajectory(t0_ns, Eigen::Vector2d(1.0, 2.0), c);
}

TEST(Trajectory, EvaluatesPiecesAtLocalAndAbsoluteTimes) {
  const std::int64_t t0 = 1'700'000'000'123'456'789;  // a mission-clock stamp
  const Trajectory traj = hand_made(t0);
  EXPECT_EQ(traj.pieces(), 2);
  EXPECT_EQ(traj.dim(), 2);
  EXPECT_DOUBLE_EQ(traj.duration(), 3.0);
  EXPECT_DOUBLE_EQ(traj.local_time(t0 + 1'500'000'000), 1.5);  // exact: the integer difference comes first

  const double t = traj.local_time(t0 + 1'500'000'000);  // piece 1, s = 0.5
  EXPECT_EQ(traj.locate(t).first, 1);
  EXPECT_DOUBLE_EQ(traj.locate(t).second, 0.5);
  EXPECT_TRUE(traj.position(t).isApprox(Eigen::Vector2d(6 - 0.125, 3.5)));
  EXPECT_TRUE(traj.velocity(t).isApprox(Eigen::Vector2d(-0.75, 5)));
  EXPECT_TRUE(traj.acceleration(t).isApprox(Eigen::Vector2d(-3, 0)));
  EXPECT_TRUE(traj.jerk(t).isApprox(Eigen::Vector2d(-6, 0)));
  EXPECT_TRUE(traj.position(0.5).isApprox(Eigen::Vector2d(1 + 1 + 0.75, 1.0 / 32)));
  EXPECT_TRUE(traj.derivative(0.5, 4).isApprox(Eigen::Vector2d(0, 120 * 0.5)));

  // Clamped outside [0, T_Sigma]: before the start the start state, after the end the end state.
  EXPECT_TRUE(traj.position(-1.0).isApprox(traj.position(0.0)));
  EXPECT_TRUE(traj.position(10.0).isApprox(Eigen::Vector2d(6 - 8, 11)));

  const Eigen::MatrixXd samples = traj.sample(7);
  ASSERT_EQ(samples.cols(), 7);
  for (int k = 0; k < 7; ++k) EXPECT_TRUE(samples.col(k).isApprox(traj.position(0.5 * k))) << k;
}

// Each derivative is the time derivative of the one below, across piece boundaries of a MINCO
// trajectory (central differences inside pieces).
TEST(Trajectory, DerivativesAreTimeDerivatives) {
  std::mt19937 rng(11);
  const test::Problem p = test::random_problem(3, 5, rng);
  Minco minco(p.head, p.tail, 5);
  minco.set_parameters(p.q, p.T);
  const Trajectory traj = minco.trajectory(0);
  const double h = 1e-5;
  for (double t = 0.05; t < traj.duration() - 0.05; t += 0.173)
    for (int k = 0; k < 4; ++k) {
      const Eigen::VectorXd numeric = (traj.derivative(t + h, k) - traj.derivative(t - h, k)) / (2 * h);
      EXPECT_LE((numeric - traj.derivative(t, k + 1)).norm(), 1e-5 * (1 + numeric.norm())) << "t=" << t << " k=" << k;
    }
}

// What the message conversion does: take the parts out, build a trajectory from them.
TEST(Trajectory, PartsRoundTripExactly) {
  std::mt19937 rng(12);
  const test::Problem p = test::random_problem(5, 4, rng);
  Minco minco(p.head, p.tail, 4);
  minco.set_parameters(p.q, p.T);
  const Trajectory a = minco.trajectory(1'700'000'000'987'654'321);
  const Trajectory b(a.t0_ns(), a.durations(), a.coeffs());
  EXPECT_EQ(b.t0_ns(), a.t0_ns());
  EXPECT_EQ(b.durations(), a.durations());
  EXPECT_EQ(b.coeffs(), a.coeffs());
  EXPECT_EQ(b.sample(50, 2), a.sample(50, 2));
}

TEST(Trajectory, RejectsBadParts) {
  const Eigen::MatrixXd c = Eigen::MatrixXd::Zero(12, 3);
  EXPECT_THROW(Trajectory(0, Eigen::VectorXd(), Eigen::MatrixXd()), std::invalid_argument);
  EXPECT_THROW(Trajectory(0, Eigen::Vector3d(1, 1, 1), c), std::invalid_argument);  // 18 rows needed
  EXPECT_THROW(Trajectory(0, Eigen::Vector2d(1, 0), c), std::invalid_argument);
  EXPECT_THROW(Trajectory(0, Eigen::Vector2d(1, NAN), c), std::invalid_argument);
  Eigen::MatrixXd nan_c = c;
  nan_c(4, 1) = NAN;
  EXPECT_THROW(Trajectory(0, Eigen::Vector2d(1, 1), nan_c), std::invalid_argument);
  EXPECT_THROW(Trajectory().position(0.0), std::logic_error);
  EXPECT_THROW(hand_made(0).sample(1), std::invalid_argument);
  EXPECT_THROW(hand_made(0).derivative(0.0, 6), std::invalid_argument);
}

}  // namespace
}  // namespace dg::traj
