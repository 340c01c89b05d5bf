#include "traj/minco.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "support.hpp"
#include "traj/banded.hpp"
#include "traj/time_map.hpp"

namespace dg::traj {
namespace {

using test::Problem;
using test::random_problem;

// Natural-basis row beta^(k)(s), written out independently of traj::basis.
Eigen::RowVectorXd beta(double s, int k) {
  Eigen::RowVectorXd b = Eigen::RowVectorXd::Zero(6);
  for (int n = k; n < 6; ++n) {
    double f = 1.0;
    for (int j = n - k + 1; j <= n; ++j) f *= j;
    b(n) = f * std::pow(s, n - k);
  }
  return b;
}

// The minimum-jerk problem posed directly: minimize sum_i c_i' Q(T_i) c_i subject to the boundary
// states, both pieces meeting each waypoint and continuity of velocity and acceleration only; solved
// as one dense KKT system. Continuity of jerk and snap is not imposed: it must come out of optimality.
Eigen::MatrixXd dense_kkt_coeffs(const Problem& p) {
  const int M = static_cast<int>(p.T.size()), D = static_cast<int>(p.head.rows()), n = 6 * M;
  const int m = 6 + 4 * (M - 1);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m), rhs = Eigen::MatrixXd::Zero(n + m, D);
  for (int i = 0; i < M; ++i) {
    const double T = p.T(i);
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(6, 6);  // integral of the squared jerk = c' Q c
    Q(3, 3) = 36 * T;
    Q(3, 4) = Q(4, 3) = 72 * std::pow(T, 2);
    Q(4, 4) = 192 * std::pow(T, 3);
    Q(3, 5) = Q(5, 3) = 120 * std::pow(T, 3);
    Q(4, 5) = Q(5, 4) = 360 * std::pow(T, 4);
    Q(5, 5) = 720 * std::pow(T, 5);
    K.block(6 * i, 6 * i, 6, 6) = 2 * Q;
  }
  int row = n;
  auto constrain = [&](int piece, const Eigen::RowVectorXd& b, int other, const Eigen::RowVectorXd& b_other,
                       const Eigen::RowVectorXd& value) {
    K.block(row, 6 * piece, 1, 6) += b;
    if (other >= 0) K.block(row, 6 * other, 1, 6) -= b_other;
    rhs.row(row) = value;
    ++row;
  };
  const Eigen::RowVectorXd zero = Eigen::RowVectorXd::Zero(D);
  for (int k = 0; k < 3; ++k) constrain(0, beta(0, k), -1, {}, p.head.col(k).transpose());
  for (int i = 0; i + 1 < M; ++i) {
    constrain(i, beta(p.T(i), 0), -1, {}, p.q.col(i).transpose());
    constrain(i + 1, beta(0, 0), -1, {}, p.q.col(i).transpose());
    for (int k = 1; k < 3; ++k) constrain(i, beta(p.T(i), k), i + 1, beta(0, k), zero);
  }
  for (int k = 0; k < 3; ++k) constrain(M - 1, beta(p.T(M - 1), k), -1, {}, p.tail.col(k).transpose());
  K.bottomLeftCorner(m, n) = K.block(n, 0, m, n);
  K.topRightCorner(n, m) = K.block(n, 0, m, n).transpose();
  return K.fullPivLu().solve(rhs).topRows(n);
}

template <int Dim = Eigen::Dynamic>
MincoN<Dim> solved(const Problem& p) {
  MincoN<Dim> minco(p.head, p.tail, static_cast<int>(p.T.size()));
  minco.set_parameters(p.q, p.T);
  return minco;
}

// The solver of D = Dim (Dim = Eigen::Dynamic: the banded reference for each D in {1, 3, 5}) against
// the dense KKT solve. (Durations of 0.5-2 s: with pieces of 0.05 and 20 s the dense LU of the KKT
// system is the one that is wrong, while both MINCO solvers still meet every condition.)
template <int Dim>
void expect_matches_dense_kkt(std::mt19937& rng) {
  for (int D : {1, 3, 5}) {
    if (Dim != Eigen::Dynamic && D != Dim) continue;
    for (int M : {1, 2, 5, 12}) {
      const Problem p = random_problem(D, M, rng);
      const Eigen::MatrixXd expected = dense_kkt_coeffs(p);
      const Eigen::MatrixXd got = solved<Dim>(p).coeffs();
      ASSERT_EQ(got.rows(), 6 * M);
      ASSERT_EQ(got.cols(), D);
      EXPECT_LE((got - expected).cwiseAbs().maxCoeff(), 1e-8 * expected.cwiseAbs().maxCoeff())
          << "D=" << D << " M=" << M;
    }
  }
}

TEST(Minco, MatchesDenseKktSolve) {
  std::mt19937 rng(1);
  expect_matches_dense_kkt<Eigen::Dynamic>(rng);
}

// The reduced form of a fixed D is another algorithm than the reference: it meets the dense solve on
// its own.
TEST(MincoN, MatchesDenseKktSolve) {
  std::mt19937 rng(11);
  expect_matches_dense_kkt<3>(rng);
  expect_matches_dense_kkt<5>(rng);
}

// Every condition of the solution, at durations drawn from [t_min, t_max]: boundary states, waypoints and
// continuity up to snap, relative to the largest coefficient.
template <int Dim>
void expect_continuous_through_waypoints(std::mt19937& rng, double t_min, double t_max, double tolerance) {
  const Problem p = random_problem(3, 6, rng, t_min, t_max);
  const Eigen::MatrixXd c = solved<Dim>(p).coeffs();
  const double scale = c.cwiseAbs().maxCoeff();
  auto eval = [&](int piece, double s, int k) {
    return Eigen::VectorXd(c.middleRows(6 * piece, 6).transpose() * beta(s, k).transpose());
  };
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE((eval(0, 0, k) - p.head.col(k)).norm(), tolerance * scale);
    EXPECT_LE((eval(5, p.T(5), k) - p.tail.col(k)).norm(), tolerance * scale);
  }
  for (int i = 0; i < 5; ++i) {
    EXPECT_LE((eval(i, p.T(i), 0) - p.q.col(i)).norm(), tolerance * scale) << "waypoint " << i;
    for (int k = 0; k <= 4; ++k)
      EXPECT_LE((eval(i, p.T(i), k) - eval(i + 1, 0, k)).norm(), tolerance * scale)
          << "waypoint " << i << " derivative " << k;
  }
}

TEST(Minco, ContinuousUpToSnapAndThroughWaypoints) {
  std::mt19937 rng(2);
  expect_continuous_through_waypoints<Eigen::Dynamic>(rng, 0.2, 3.0, 1e-10);
  expect_continuous_through_waypoints<Eigen::Dynamic>(rng, 0.05, 20.0, 1e-9);
}

TEST(MincoN, ContinuousUpToSnapAndThroughWaypoints) {
  std::mt19937 rng(12);
  expect_continuous_through_waypoints<3>(rng, 0.2, 3.0, 1e-10);
  expect_continuous_through_waypoints<3>(rng, 0.05, 20.0, 1e-8);
}

TEST(Minco, EnergyMatchesQuadratureOfSquaredJerk) {
  std::mt19937 rng(3);
  const Problem p = random_problem(3, 4, rng);
  const Minco minco = solved(p);
  const Trajectory traj = minco.trajectory(0);
  // 3-point Gauss-Legendre is exact for the quartic squared jerk of each piece.
  const double nodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, weights[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  double integral = 0.0, start = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k)
      integral += 0.5 * p.T(i) * weights[k] * traj.jerk(start + 0.5 * p.T(i) * (1.0 + nodes[k])).squaredNorm();
    start += p.T(i);
  }
  EXPECT_NEAR(minco.energy(), integral, 1e-10 * integral);
}

// K(q, T) = jerk energy + w . c (w random, so that every coefficient's partial is in play),
// differentiated through the coefficients and directly, against differences.
template <int Dim>
void expect_gradient_matches_differences(int D, std::mt19937& rng) {
  const int M = 7;
  const Problem p = random_problem(D, M, rng);
  MincoN<Dim> minco(p.head, p.tail, M);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::MatrixXd w = Eigen::MatrixXd::NullaryExpr(6 * M, D, [&] { return u(rng); });
  const Eigen::Index nq = static_cast<Eigen::Index>(D) * (M - 1);
  auto cost = [&](const Eigen::VectorXd& x) {
    minco.set_parameters(Eigen::Map<const Eigen::MatrixXd>(x.data(), D, M - 1), x.tail(M));
    return minco.energy() + (w.array() * minco.coeffs().array()).sum();
  };
  Eigen::VectorXd x(nq + M);
  x << Eigen::Map<const Eigen::VectorXd>(p.q.data(), nq), p.T;
  cost(x);
  typename MincoN<Dim>::Coeffs gc = w;
  typename MincoN<Dim>::Waypoints gq;
  Eigen::VectorXd gT = Eigen::VectorXd::Zero(M), gT_total;
  minco.add_energy_grad(gc, gT);
  minco.propagate_grad(gc, gT, gq, gT_total);
  const Eigen::VectorXd numeric = test::numeric_gradient(cost, x, 1e-4);
  EXPECT_LE(test::relative_error(Eigen::Map<const Eigen::VectorXd>(gq.data(), nq), numeric.head(nq)), 1e-6)
      << "Dim=" << Dim << " D=" << D;
  EXPECT_LE(test::relative_error(gT_total, numeric.tail(M)), 1e-6) << "Dim=" << Dim << " D=" << D;
}

TEST(Minco, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(4);
  for (int D : {3, 5}) expect_gradient_matches_differences<Eigen::Dynamic>(D, rng);
}

TEST(MincoN, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(14);
  expect_gradient_matches_differences<3>(3, rng);
  expect_gradient_matches_differences<5>(5, rng);
}

TEST(Minco, RejectsBadInputAndKeepsPreviousSolution) {
  std::mt19937 rng(5);
  const Problem p = random_problem(3, 4, rng);
  Minco minco = solved(p);
  const Eigen::MatrixXd before = minco.coeffs();
  Eigen::VectorXd bad_T = p.T;
  bad_T(2) = 0.0;
  EXPECT_THROW(minco.set_parameters(p.q, bad_T), std::invalid_argument);
  bad_T(2) = std::nan("");
  EXPECT_THROW(minco.set_parameters(p.q, bad_T), std::invalid_argument);
  EXPECT_THROW(minco.set_parameters(p.q.leftCols(2), p.T), std::invalid_argument);
  Eigen::MatrixXd bad_q = p.q;
  bad_q(1, 1) = INFINITY;
  EXPECT_THROW(minco.set_parameters(bad_q, p.T), std::invalid_argument);
  EXPECT_EQ(minco.coeffs(), before);
  EXPECT_NO_THROW(minco.energy());

  EXPECT_THROW(Minco(p.head, p.tail, 0), std::invalid_argument);
  EXPECT_THROW(Minco(p.head, p.tail.topRows(2), 3), std::invalid_argument);
  EXPECT_THROW(Minco(p.head.leftCols(2), p.tail.leftCols(2), 3), std::invalid_argument);
  EXPECT_THROW(Minco(p.head, p.tail, 4).energy(), std::logic_error);
}

// |a - b| / |b| over all entries (0 for empty matrices).
double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

// MincoN<Dim> against the any-dimension Minco, the reference, on one random problem: coefficients,
// energy, and the gradients of a cost made of the energy and random partials (as penalties add).
template <int Dim>
void expect_matches_any_dimension(int M, std::mt19937& rng) {
  const Problem p = random_problem(Dim, M, rng);
  Minco any(p.head, p.tail, M);
  MincoN<Dim> fixed(p.head, p.tail, M);
  any.set_parameters(p.q, p.T);
  fixed.set_parameters(p.q, p.T);
  EXPECT_LE(relative(fixed.coeffs(), any.coeffs()), 1e-10) << "D=" << Dim << " M=" << M;
  EXPECT_NEAR(fixed.energy(), any.energy(), 1e-10 * any.energy()) << "D=" << Dim << " M=" << M;

  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd gc = Eigen::MatrixXd::NullaryExpr(6 * M, Dim, [&] { return u(rng); }), gq;
  Eigen::VectorXd gT = Eigen::VectorXd::NullaryExpr(M, [&] { return u(rng); }), gT_total;
  typename MincoN<Dim>::Coeffs gc_fixed = gc;
  typename MincoN<Dim>::Waypoints gq_fixed;
  Eigen::VectorXd gT_fixed = gT, gT_total_fixed;
  any.add_energy_grad(gc, gT);
  fixed.add_energy_grad(gc_fixed, gT_fixed);
  any.propagate_grad(gc, gT, gq, gT_total);
  fixed.propagate_grad(gc_fixed, gT_fixed, gq_fixed, gT_total_fixed);
  EXPECT_LE(relative(gc_fixed, gc), 1e-10) << "D=" << Dim << " M=" << M;
  EXPECT_LE(relative(gq_fixed, gq), 1e-10) << "D=" << Dim << " M=" << M;
  EXPECT_LE(relative(gT_total_fixed, gT_total), 1e-10) << "D=" << Dim << " M=" << M;
}

TEST(MincoN, MatchesAnyDimension) {
  std::mt19937 rng(8);
  for (int M : {1, 2, 5, 10, 50}) {
    expect_matches_any_dimension<3>(M, rng);
    expect_matches_any_dimension<5>(M, rng);
  }
}

TEST(MincoN, RejectsOtherDimensions) {
  std::mt19937 rng(9);
  const Problem p = random_problem(5, 3, rng);
  EXPECT_THROW(MincoN<3>(p.head, p.tail, 3), std::invalid_argument);
  EXPECT_NO_THROW(MincoN<5>(p.head, p.tail, 3));
  MincoN<5> minco(p.head, p.tail, 3);
  EXPECT_THROW(minco.set_parameters(p.q.topRows(3), p.T), std::invalid_argument);
}

TEST(BandedSystem, SolvesMatchDenseSolves) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int n = 40, lower = 3, upper = 5;
  BandedSystem<lower, upper> banded;
  banded.reset(n);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - lower); j <= std::min(n - 1, i + upper); ++j)
      dense(i, j) = banded(i, j) = (i == j ? 10.0 : 0.0) + u(rng);
  const Eigen::MatrixXd b = Eigen::MatrixXd::NullaryExpr(n, 2, [&] { return u(rng); });
  banded.factorize();
  Eigen::MatrixXd x = b, xt = b;
  banded.solve(x);
  banded.solve_transposed(xt);
  EXPECT_LE((dense * x - b).norm(), 1e-12 * b.norm());
  EXPECT_LE((dense.transpose() * xt - b).norm(), 1e-12 * b.norm());
}

TEST(TimeMap, DerivativeInverseAndMonotonicity) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  Eigen::VectorXd tau(50), grad(50);
  for (int i = 0; i < 50; ++i) {
    tau(i) = i == 0 ? 0.0 : u(rng);
    grad(i) = time_from_tau_grad(tau(i));
  }
  // T(tau) is separable, so the gradient of sum_i T(tau_i) is the vector of derivatives.
  auto total = [](const Eigen::VectorXd& t) { return t.unaryExpr([](double v) { return time_from_tau(v); }).sum(); };
  EXPECT_LE(test::relative_error(grad, test::numeric_gradient(total, tau, 1e-4)), 1e-6);
  for (int i = 0; i < 50; ++i) {
    const double T = time_from_tau(tau(i));
    EXPECT_GT(T, 0.0);
    EXPECT_GT(grad(i), 0.0);
    EXPECT_NEAR(tau_from_time(T), tau(i), 1e-9 * std::max(1.0, std::abs(tau(i))));
  }
  EXPECT_EQ(time_from_tau(0.0), 1.0);
  EXPECT_THROW(tau_from_time(0.0), std::invalid_argument);
  EXPECT_THROW(tau_from_time(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dg::traj
