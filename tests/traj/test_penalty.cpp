#include "traj/penalty.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support.hpp"
#include "traj/minco.hpp"
#include "traj/objective.hpp"
#include "traj/time_map.hpp"

namespace dg::traj {
namespace {

// Tracking a moving reference r(t) at the sample's absolute time, as the agent planner's formation
// term does with its slot on the DVS trajectory: P = w |p - r(t)|^2, so dP/dt = -2w (p - r).r'(t).
PenaltyTerm tracking(double w) {
  return [w](const Sample& s, SampleGrad& g) {
    Eigen::VectorXd r(s.p.size()), dr(s.p.size());
    for (Eigen::Index d = 0; d < r.size(); ++d) {
      r(d) = std::sin(0.7 * s.t + d) + 0.3 * d * s.t;
      dr(d) = 0.7 * std::cos(0.7 * s.t + d) + 0.3 * d;
    }
    const Eigen::VectorXd e = s.p - r;
    g.p += 2 * w * e;
    g.t += -2 * w * e.dot(dr);
    return w * e.squaredNorm();
  };
}

// Penalty alone, as a function of (q, T) through MINCO, against finite differences. Each term alone,
// so that neither hides an error in the other behind its larger gradient, then both together.
TEST(SampledPenalty, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(21);
  const int D = 3, M = 5, nq = D * (M - 1);
  const test::Problem p = test::random_problem(D, M, rng);
  Eigen::VectorXd x(nq + M);
  x << Eigen::Map<const Eigen::VectorXd>(p.q.data(), nq), p.T;
  const PenaltyTerm limits = dynamic_limits(1.0, 2.0, 10.0, 3.0), track = tracking(2.0);
  for (const auto& terms : {std::vector<PenaltyTerm>{limits}, {track}, {limits, track}}) {
    Minco minco(p.head, p.tail, M);
    SampledPenalty penalty(12, terms);
    const double t0 = 3.5;
    Eigen::MatrixXd gc(6 * M, D);
    Eigen::VectorXd gT(M);
    auto cost = [&](const Eigen::VectorXd& y) {
      minco.set_parameters(Eigen::Map<const Eigen::MatrixXd>(y.data(), D, M - 1), y.tail(M));
      gc.setZero();
      gT.setZero();
      return penalty.accumulate(minco.coeffs(), minco.durations(), t0, gc, gT);
    };
    const Eigen::VectorXd numeric = test::numeric_gradient(cost, x);
    ASSERT_GT(cost(x), 0.0);
    Eigen::MatrixXd gq;
    Eigen::VectorXd gT_total;
    minco.propagate_grad(gc, gT, gq, gT_total);
    EXPECT_LE(test::relative_error(Eigen::Map<const Eigen::VectorXd>(gq.data(), nq), numeric.head(nq)), 1e-6)
        << terms.size() << " terms";
    EXPECT_LE(test::relative_error(gT_total, numeric.tail(M)), 1e-6) << terms.size() << " terms";
  }
}

// The worked example of a planner objective: energy + rho * T_Sigma + velocity and acceleration
// limits + a time-dependent term, over x = [q, tau], against finite differences; each term alone and
// both, in 3-D (agent) and 5-D (DVS).
TEST(MincoObjective, FullGradientMatchesFiniteDifferences) {
  std::mt19937 rng(22);
  const PenaltyTerm limits = dynamic_limits(2.0, 3.0, 5.0, 1.0), track = tracking(20.0);
  for (int D : {3, 5})
    for (const auto& terms : {std::vector<PenaltyTerm>{limits}, {track}, {limits, track}}) {
      const int M = 6;
      const test::Problem p = test::random_problem(D, M, rng);
      MincoObjective f(p.head, p.tail, M, 7.0, SampledPenalty(10, terms), 1.25);
      const Eigen::VectorXd x = f.pack(p.q, p.T);
      ASSERT_EQ(x.size(), D * (M - 1) + M);
      Eigen::VectorXd g, scratch;
      f(x, g);
      EXPECT_GT(f.parts().penalty, 0.1 * f.parts().energy) << "the penalty must matter for the check to mean much";
      EXPECT_NEAR(f.parts().time, 7.0 * p.T.sum(), 1e-12);
      const Eigen::VectorXd numeric =
          test::numeric_gradient([&](const Eigen::VectorXd& y) { return f(y, scratch); }, x);
      const Eigen::Index nq = D * (M - 1);
      EXPECT_LE(test::relative_error(g.head(nq), numeric.head(nq)), 1e-6)
          << "q, D=" << D << ", " << terms.size() << " terms";
      EXPECT_LE(test::relative_error(g.tail(M), numeric.tail(M)), 1e-6)
          << "tau, D=" << D << ", " << terms.size() << " terms";
    }
}

// The planners' objectives at a fixed dimension against the any-dimension one: the same cost,
// gradient and trajectory, penalties included.
template <int Dim>
void expect_objective_matches_any_dimension(const std::vector<PenaltyTerm>& terms, std::mt19937& rng) {
  const int M = 6;
  const test::Problem p = test::random_problem(Dim, M, rng);
  MincoObjective any(p.head, p.tail, M, 7.0, SampledPenalty(10, terms), 1.25);
  MincoObjectiveN<Dim> fixed(p.head, p.tail, M, 7.0, SampledPenalty(10, terms), 1.25);
  const Eigen::VectorXd x = any.pack(p.q, p.T);
  Eigen::VectorXd g_any, g_fixed;
  const double cost = any(x, g_any);
  EXPECT_NEAR(fixed(x, g_fixed), cost, 1e-10 * cost) << "D=" << Dim;
  EXPECT_LE(test::relative_error(g_fixed, g_any), 1e-10) << "D=" << Dim;
  const Eigen::MatrixXd c_any = any.trajectory(x, 0).coeffs(), c_fixed = fixed.trajectory(x, 0).coeffs();
  EXPECT_LE((c_fixed - c_any).norm(), 1e-10 * c_any.norm()) << "D=" << Dim;
}

TEST(MincoObjectiveN, MatchesAnyDimension) {
  std::mt19937 rng(23);
  const std::vector<PenaltyTerm> terms = {dynamic_limits(2.0, 3.0, 5.0, 1.0), tracking(20.0)};
  expect_objective_matches_any_dimension<3>(terms, rng);
  expect_objective_matches_any_dimension<5>(terms, rng);
}

TEST(MincoObjective, PacksUnpacksAndRejectsBadInput) {
  std::mt19937 rng(23);
  const test::Problem p = test::random_problem(3, 4, rng);
  MincoObjective f(p.head, p.tail, 4, 1.0);
  const Eigen::VectorXd x = f.pack(p.q, p.T);
  EXPECT_EQ(f.waypoints(x), p.q);
  EXPECT_LE((f.durations(x) - p.T).cwiseAbs().maxCoeff(), 1e-12);
  const Trajectory traj = f.trajectory(x, 42);
  EXPECT_EQ(traj.t0_ns(), 42);
  EXPECT_TRUE(traj.position(p.T(0)).isApprox(p.q.col(0), 1e-9));

  Eigen::VectorXd g, bad = x;
  bad(2) = NAN;
  EXPECT_TRUE(std::isnan(f(bad, g)));
  bad = x;
  bad(bad.size() - 1) = -1e200;  // T underflows to 0
  EXPECT_TRUE(std::isnan(f(bad, g)));
  EXPECT_THROW(f(x.head(5), g), std::invalid_argument);
  EXPECT_THROW(f.pack(p.q.leftCols(2), p.T), std::invalid_argument);
  EXPECT_THROW(MincoObjective(p.head, p.tail, 4, -1.0), std::invalid_argument);
}

// Trapezoid weights and absolute sample times: a constant density integrates to T_Sigma and the
// density P = t (linear, so the trapezoid rule is exact) to the integral of t over [t0, t0 + T_Sigma].
TEST(SampledPenalty, IntegratesOverAbsoluteTime) {
  std::mt19937 rng(24);
  const test::Problem p = test::random_problem(2, 4, rng);
  Minco minco(p.head, p.tail, 4);
  minco.set_parameters(p.q, p.T);
  Eigen::MatrixXd gc = Eigen::MatrixXd::Zero(24, 2);
  Eigen::VectorXd gT = Eigen::VectorXd::Zero(4);
  const double t0 = 10.0, total = p.T.sum();
  SampledPenalty one(5, {[](const Sample&, SampleGrad&) { return 1.0; }});
  EXPECT_NEAR(one.accumulate(minco.coeffs(), p.T, t0, gc, gT), total, 1e-12);
  SampledPenalty time(3, {[](const Sample& s, SampleGrad& g) {
                        g.t += 1.0;
                        return s.t;
                      }});
  gT.setZero();
  EXPECT_NEAR(time.accumulate(minco.coeffs(), p.T, t0, gc, gT), total * t0 + 0.5 * total * total, 1e-10);
  // d/dT_i of the integral of t over [t0, t0 + T_Sigma] is the density at the end, t0 + T_Sigma.
  EXPECT_LE((gT.array() - (t0 + total)).abs().maxCoeff(), 1e-10);
  EXPECT_THROW(SampledPenalty(0), std::invalid_argument);
  EXPECT_THROW(SampledPenalty(4, {PenaltyTerm()}), std::invalid_argument);
}

TEST(PenaltyHelpers, CubicAndSmoothedL1AreC1WithMatchingSlopes) {
  EXPECT_EQ(cubic_penalty(-0.3).value, 0.0);
  EXPECT_DOUBLE_EQ(cubic_penalty(0.5).value, 0.125);
  const double mu = 0.2;
  EXPECT_EQ(smoothed_l1(-1.0, mu).value, 0.0);
  EXPECT_DOUBLE_EQ(smoothed_l1(1.0, mu).value, 1.0 - 0.1);
  EXPECT_NEAR(smoothed_l1(mu - 1e-12, mu).value, 0.5 * mu, 1e-11);  // continuous at mu
  EXPECT_NEAR(smoothed_l1(mu - 1e-12, mu).slope, 1.0, 1e-10);
  for (double x : {-0.1, 0.01, 0.05, 0.13, 0.19, 0.3, 1.5}) {
    const double h = 1e-6;
    EXPECT_NEAR(smoothed_l1(x, mu).slope, (smoothed_l1(x + h, mu).value - smoothed_l1(x - h, mu).value) / (2 * h), 1e-8)
        << x;
    EXPECT_NEAR(cubic_penalty(x).slope, (cubic_penalty(x + h).value - cubic_penalty(x - h).value) / (2 * h), 1e-8) << x;
  }
  EXPECT_THROW(smoothed_l1(0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(dynamic_limits(0.0, 1.0, 1.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dg::traj
