#include "traj/lbfgs.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>

#include "traj/objective.hpp"
#include "traj/penalty.hpp"

namespace dg::traj {
namespace {

// Chained Rosenbrock: sum_i 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2, minimum 0 at x = 1.
double rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  double f = 0.0;
  g.setZero();
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x(i + 1) - x(i) * x(i), b = 1.0 - x(i);
    f += 100.0 * a * a + b * b;
    g(i) += -400.0 * a * x(i) - 2.0 * b;
    g(i + 1) += 200.0 * a;
  }
  return f;
}

TEST(Lbfgs, RosenbrockTwoDimensions) {
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  LbfgsParams params;
  params.g_epsilon = 1e-9;
  const LbfgsResult r = minimize(rosenbrock, x, params);
  EXPECT_EQ(r.status, LbfgsStatus::Converged) << to_string(r.status);
  EXPECT_LE((x - Eigen::Vector2d::Ones()).norm(), 1e-7);
  EXPECT_LE(r.cost, 1e-14);
  EXPECT_GT(r.iterations, 5);  // the banana valley is not solved by luck in one step
  EXPECT_LT(r.iterations, 200);
}

TEST(Lbfgs, RosenbrockHundredDimensions) {
  Eigen::VectorXd x(100);
  for (Eigen::Index i = 0; i < 100; ++i) x(i) = i % 2 ? 1.0 : -1.2;
  LbfgsParams params;
  params.g_epsilon = 1e-9;
  params.max_iterations = 5000;
  const LbfgsResult r = minimize(rosenbrock, x, params);
  EXPECT_EQ(r.status, LbfgsStatus::Converged) << to_string(r.status);
  EXPECT_LE((x - Eigen::VectorXd::Ones(100)).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LE(r.cost, 1e-12);
}

TEST(Lbfgs, ConvexQuadraticReachesClosedForm) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 30;
  const Eigen::MatrixXd R = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
  const Eigen::MatrixXd A = R * R.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);  // SPD, cond ~ 1e3
  const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  const Eigen::VectorXd expected = A.llt().solve(b);
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = A * x - b;
    return 0.5 * x.dot(A * x) - b.dot(x);
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  LbfgsParams params;
  params.g_epsilon = 1e-10;  // |x - x*| <= |g| / lambda_min ~ 3e-9
  params.past = 0;           // near x* the cost stalls in rounding; only the gradient tells
  const LbfgsResult r = minimize(f, x, params);
  EXPECT_EQ(r.status, LbfgsStatus::Converged) << to_string(r.status);
  EXPECT_LE((x - expected).norm(), 1e-8 * expected.norm());
}

// Kinks at the minimizer (x_i = 0 for the first two components): the weak-Wolfe bisection must not
// stall, and the solver must still get close to the closed-form minimizer of
// f = |x_0| + 2 |x_1| + 0.5 |x - c|^2, which is the soft threshold of c.
TEST(Lbfgs, PiecewiseSmoothCostTerminatesNearMinimum) {
  const Eigen::Vector3d c(0.5, -1.5, 2.0), w(1.0, 2.0, 0.0);
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = (x - c).eval();
    for (int i = 0; i < 3; ++i) g(i) += w(i) * (x(i) > 0 ? 1.0 : (x(i) < 0 ? -1.0 : 0.0));
    return w.dot(x.cwiseAbs()) + 0.5 * (x - c).squaredNorm();
  };
  const Eigen::Vector3d expected(0.0, 0.0, 2.0);
  Eigen::VectorXd grad(3), x = Eigen::Vector3d(3.0, 3.0, -3.0);
  const double f_min = f(expected, grad);
  LbfgsParams params;
  params.delta = 1e-10;
  const LbfgsResult r = minimize(f, x, params);
  EXPECT_TRUE(r.status == LbfgsStatus::Converged || r.status == LbfgsStatus::ConvergedDelta) << to_string(r.status);
  EXPECT_LE(r.cost - f_min, 1e-8);
  EXPECT_LE((x - expected).norm(), 1e-4);
}

TEST(Lbfgs, ReportsStatusesAndKeepsLastIterate) {
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  LbfgsParams params;
  params.max_iterations = 3;
  LbfgsResult r = minimize(rosenbrock, x, params);
  EXPECT_EQ(r.status, LbfgsStatus::MaxIterations);
  EXPECT_EQ(r.iterations, 3);
  Eigen::VectorXd g(2);
  EXPECT_EQ(r.cost, rosenbrock(x, g));  // the returned cost belongs to the returned x

  x << 1.0, 1.0;  // already at the minimum
  r = minimize(rosenbrock, x);
  EXPECT_EQ(r.status, LbfgsStatus::Converged);
  EXPECT_EQ(r.iterations, 0);

  auto nan_f = [](const Eigen::VectorXd&, Eigen::VectorXd& g) {
    g.setZero();
    return std::nan("");
  };
  EXPECT_EQ(minimize(nan_f, x).status, LbfgsStatus::NaN);

  // An objective that is NaN beyond x_0 > 2 is a domain the line search must back out of.
  auto domain_f = [](const Eigen::VectorXd& y, Eigen::VectorXd& g) {
    if (y(0) > 2.0) return std::nan("");
    g = 2.0 * (y - Eigen::Vector2d(1.9, 0.0));
    return (y - Eigen::Vector2d(1.9, 0.0)).squaredNorm();
  };
  x << -50.0, 0.0;
  r = minimize(domain_f, x);
  EXPECT_EQ(r.status, LbfgsStatus::Converged) << to_string(r.status);
  EXPECT_NEAR(x(0), 1.9, 1e-5);

  // A throwing objective leaves x at the last accepted iterate.
  int calls = 0;
  auto throwing = [&](const Eigen::VectorXd& y, Eigen::VectorXd& g) {
    if (++calls > 4) throw std::runtime_error("boom");
    return rosenbrock(y, g);
  };
  x << -1.2, 1.0;
  Eigen::VectorXd before = x;
  try {
    minimize(throwing, x);
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(x.allFinite());
  EXPECT_LE(rosenbrock(x, g), rosenbrock(before, g));

  params = LbfgsParams();
  params.c2 = 1e-5;  // c2 < c1
  EXPECT_THROW(minimize(rosenbrock, x, params), std::invalid_argument);
  Eigen::VectorXd empty;
  EXPECT_THROW(minimize(rosenbrock, empty), std::invalid_argument);
}

// End to end: a 3-D, 8-piece rest-to-rest flight with speed and acceleration limits and a time
// weight that pushes against them; the solution must fly at the limits, not beyond.
TEST(Lbfgs, MincoProblemWithLimitsEndsFeasible) {
  const int M = 8;
  const double v_max = 3.0, a_max = 1.5;
  Eigen::MatrixXd head = Eigen::MatrixXd::Zero(3, 3), tail = Eigen::MatrixXd::Zero(3, 3);
  tail.col(0) << 20.0, 8.0, 3.0;
  MincoObjective f(head, tail, M, 20.0, SampledPenalty(16, {dynamic_limits(v_max, a_max, 1e4, 1e4)}));
  Eigen::MatrixXd q(3, M - 1);
  for (int i = 0; i < M - 1; ++i) q.col(i) = tail.col(0) * (i + 1.0) / M;
  Eigen::VectorXd x = f.pack(q, Eigen::VectorXd::Constant(M, tail.col(0).norm() / M / v_max));
  const LbfgsResult r = minimize(std::ref(f), x);
  EXPECT_TRUE(r.status == LbfgsStatus::Converged || r.status == LbfgsStatus::ConvergedDelta) << to_string(r.status);
  const Trajectory traj = f.trajectory(x, 0);
  const Eigen::MatrixXd v = traj.sample(2000, 1), a = traj.sample(2000, 2);
  const double speed = v.colwise().norm().maxCoeff(), acc = a.colwise().norm().maxCoeff();
  EXPECT_LE(speed, 1.01 * v_max);
  EXPECT_LE(acc, 1.01 * a_max);
  // The time weight pushes against both limits, so the optimum flies at them...
  EXPECT_GE(speed, 0.97 * v_max);
  EXPECT_GE(acc, 0.97 * a_max);
  // ... and takes at least distance / v_max, plus the time to accelerate and brake.
  EXPECT_GT(traj.duration(), tail.col(0).norm() / v_max + v_max / a_max);
  EXPECT_LT(traj.duration(), 1.5 * tail.col(0).norm() / v_max);
}

}  // namespace
}  // namespace dg::traj
