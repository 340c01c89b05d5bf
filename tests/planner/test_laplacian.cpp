#include "planner/laplacian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "../traj/support.hpp"
#include "support.hpp"
#include "support/gradient.hpp"
#include "traj/objective.hpp"

namespace dg::planner {
namespace {

using test::at;
using Points = std::vector<Eigen::Vector3d>;

Points random_points(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Points p(n);
  for (Eigen::Vector3d& x : p) x = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return p;
}

// A 2 m square in the horizontal plane, and with a fifth agent above its centre.
Points square() { return {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}; }
Points pyramid() {
  Points p = square();
  p.emplace_back(0, 0, 1.5);
  return p;
}

// Another agent's plan on its own clock, started `lead` seconds before ours and lasting past our end,
// so its kinematics are smooth over every sample time the finite differences visit.
traj::Trajectory other_agent(std::mt19937& rng, std::int64_t our_t0, double lead) {
  const traj::test::Problem p = traj::test::random_problem(3, 6, rng, 2.0, 3.0);
  traj::Minco minco(p.head, p.tail, 6);
  minco.set_parameters(p.q, p.T);
  return minco.trajectory(our_t0 - static_cast<std::int64_t>(std::llround(lead * 1e9)));
}

// The term's density at position p and time t (seconds since the plan start); adds its partials to
// gp and gt as the integrator's SampleGrad would.
double density(const traj::PenaltyTerm& term, const Eigen::Vector3d& p, double t, Eigen::Vector3d& gp, double& gt) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  Eigen::Vector3d gv = z, ga = z, gj = z;
  const traj::Sample s{t, 0, 0, p, z, z, z};
  traj::SampleGrad g{gp, gv, ga, gj, gt};
  const double value = term(s, g);
  gt = g.t;
  EXPECT_TRUE(gv.isZero() && ga.isZero() && gj.isZero());
  return value;
}

TEST(NormalizedLaplacian, KnownValues) {
  Eigen::Matrix2d pair;
  pair << 1, -1, -1, 1;
  EXPECT_LE((normalized_laplacian({{0, 0, 0}, {0.3, -2, 1}}) - pair).norm(), 1e-15) << "one shape for two points";
  // Equilateral triangle: every A_ij = a^2, d_i = 2 a^2, so N_ij = 1/2 off the diagonal.
  const Eigen::MatrixXd tri = normalized_laplacian({{0, 0, 0}, {2, 0, 0}, {1, std::sqrt(3.0), 0}});
  EXPECT_LE((tri - (1.5 * Eigen::Matrix3d::Identity() - 0.5 * Eigen::Matrix3d::Ones())).norm(), 1e-15);
  std::mt19937 rng(3);
  const Eigen::MatrixXd L = normalized_laplacian(random_points(6, rng));
  EXPECT_TRUE(L == L.transpose());
  EXPECT_TRUE(L.diagonal().isOnes(0.0));
}

TEST(NormalizedLaplacian, InvariantToTranslationRotationAndScale) {
  std::mt19937 rng(11);
  const Points p = random_points(7, rng);
  const Eigen::MatrixXd L = normalized_laplacian(p);
  const Eigen::Vector3d shift(120.0, -35.0, 8.0);
  const std::vector<std::pair<const char*, Eigen::Affine3d>> moves = {
      {"translation", Eigen::Affine3d(Eigen::Translation3d(shift))},
      {"rotation about z", Eigen::Affine3d(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()))},
      {"rotation about an oblique axis",
       Eigen::Affine3d(Eigen::AngleAxisd(2.3, Eigen::Vector3d(1, -2, 0.5).normalized()))},
      {"shrink", Eigen::Affine3d(Eigen::Scaling(0.01))},
      {"grow", Eigen::Affine3d(Eigen::Scaling(25.0))},
      {"all", Eigen::Translation3d(shift) * Eigen::AngleAxisd(-1.1, Eigen::Vector3d(0.3, 0.2, 1).normalized()) *
                  Eigen::Scaling(3.5)}};
  for (const auto& [name, move] : moves) {
    Points q = p;
    for (Eigen::Vector3d& x : q) x = move * x;
    EXPECT_LE((normalized_laplacian(q) - L).norm(), 1e-13) << name;
    EXPECT_LE(laplacian_error(q, 2, L, nullptr), 1e-26) << name;
  }
}

// f tells shapes apart, and one agent pulled off its place raises f the further it goes, with a
// gradient that points away from the place (descent pulls it back).
TEST(LaplacianError, PositiveForOtherShapesAndGrowsAwayFromThePlace) {
  const Points place = pyramid();
  const Eigen::MatrixXd desired = normalized_laplacian(place);
  const Points line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  EXPECT_GT(laplacian_error(line, 0, desired, nullptr), 0.1);
  Points stretched = place;
  for (Eigen::Vector3d& x : stretched) x.x() *= 1.5;  // a rectangle under the apex: not a uniform scale
  EXPECT_GT(laplacian_error(stretched, 0, desired, nullptr), 1e-3);

  const Eigen::Vector3d away = Eigen::Vector3d(-1.0, -0.4, 0.3).normalized();
  Points p = place;
  double previous = laplacian_error(p, 0, desired, nullptr);
  EXPECT_LE(previous, 1e-28);
  for (double r = 0.25; r <= 3.0; r += 0.25) {
    p[0] = place[0] + r * away;
    Eigen::Vector3d grad;
    const double f = laplacian_error(p, 0, desired, &grad);
    EXPECT_GT(f, previous) << r;
    EXPECT_GT(grad.dot(away), 0.0) << r;
    previous = f;
  }
}

TEST(LaplacianError, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  for (int n : {3, 4, 7}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Points p = random_points(n, rng);
      Eigen::MatrixXd desired = normalized_laplacian(random_points(n, rng));
      // An asymmetric L_des (say, rounded from a file) must still get the exact gradient.
      if (trial == 0)
        desired += Eigen::MatrixXd::NullaryExpr(n, n, [&] { return 0.05 * std::normal_distribution<>()(rng); });
      const int self = std::uniform_int_distribution<int>(0, n - 1)(rng);
      Eigen::Vector3d grad;
      const double f = laplacian_error(p, self, desired, &grad);
      EXPECT_NEAR(f, laplacian_error(p, self, desired, nullptr), 1e-14);
      const Eigen::VectorXd numeric = dg::test::numeric_gradient(
          [&](const Eigen::VectorXd& x) {
            Points q = p;
            q[self] = x;
            return laplacian_error(q, self, desired, nullptr);
          },
          Eigen::VectorXd(p[self]));
      EXPECT_LE(dg::test::relative_error(grad, numeric), 1e-7) << "n = " << n << ", trial " << trial;
    }
  }
}

// One workspace through growing and shrinking n gives what a fresh one gives, to the bit: its
// buffers carry nothing from one call into the next.
TEST(LaplacianWorkspace, ReusedAcrossSizesMatchesFreshEvaluations) {
  std::mt19937 rng(19);
  LaplacianWorkspace workspace;
  for (int n : {5, 40, 3, 61, 5}) {
    const Points p = random_points(n, rng);
    const Eigen::MatrixXd desired = normalized_laplacian(random_points(n, rng));
    Eigen::MatrixX3d grad, fresh_grad;
    const double f = workspace.error(p, desired, &grad);
    EXPECT_EQ(f, LaplacianWorkspace().error(p, desired, &fresh_grad)) << n;
    EXPECT_TRUE(grad == fresh_grad) << n;
    EXPECT_EQ(workspace.error(p, desired, nullptr), f) << n;
    Eigen::Vector3d grad_last;
    EXPECT_EQ(laplacian_error(p, n - 1, desired, &grad_last), f) << n;
    EXPECT_TRUE(grad_last == grad.row(n - 1).transpose()) << n;
    EXPECT_TRUE(workspace.laplacian(p) == normalized_laplacian(p)) << n;
  }
}

// At one sample: the others taken in the documented order, dP/dp and dP/dt against finite
// differences, both added to what the SampleGrad already holds.
TEST(LaplacianFormationTerm, SampleValueAndGradients) {
  std::mt19937 rng(13);
  const std::int64_t t0 = at(3.25);
  const int self = 2;
  const std::vector<traj::Trajectory> others = {other_agent(rng, t0, 0.37), other_agent(rng, t0, 1.1),
                                                other_agent(rng, t0, 0.05)};
  const Eigen::MatrixXd desired = normalized_laplacian(square());
  const double weight = 7.0;
  const traj::PenaltyTerm term = laplacian_formation_term(others, desired, self, t0, weight);
  const Eigen::Vector3d p(0.4, -1.3, 2.0);
  for (double t : {0.0, 0.9, 4.6}) {
    Points all;
    for (const traj::Trajectory& o : others) all.push_back(o.position(o.local_time(t0) + t));
    all.insert(all.begin() + self, p);
    const Eigen::Vector3d before(0.5, -0.25, 2.0);
    Eigen::Vector3d gp = before;
    double gt = 1.5;
    EXPECT_NEAR(density(term, p, t, gp, gt), weight * laplacian_error(all, self, desired, nullptr), 1e-12) << t;
    const auto value = [&](const Eigen::Vector3d& q, double s) {
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      double g_t = 0.0;
      return density(term, q, s, g, g_t);
    };
    const Eigen::VectorXd dp =
        dg::test::numeric_gradient([&](const Eigen::VectorXd& x) { return value(x, t); }, Eigen::VectorXd(p));
    const Eigen::VectorXd dt = dg::test::numeric_gradient([&](const Eigen::VectorXd& x) { return value(p, x(0)); },
                                                          Eigen::VectorXd::Constant(1, t));
    EXPECT_LE(dg::test::relative_error(gp - before, dp), 1e-7) << t;
    EXPECT_NEAR(gt - 1.5, dt(0), 1e-7 * std::max(1.0, std::abs(dt(0)))) << t;
  }
}

// The full agent objective with the term against finite differences over waypoints and durations:
// the integrator's chain rule through the sample times carries dP/dt, on the mission clock.
TEST(LaplacianFormationTerm, ObjectiveGradientMatchesFiniteDifferences) {
  std::mt19937 rng(17);
  const std::int64_t t0 = at(3.25);
  const Eigen::MatrixXd desired = normalized_laplacian(square());
  for (int self : {0, 3}) {
    const traj::PenaltyTerm term = laplacian_formation_term(
        {other_agent(rng, t0, 0.37), other_agent(rng, t0, 0.8), other_agent(rng, t0, 0.02)}, desired, self, t0, 1e3);
    const int M = 5;
    const traj::test::Problem p = traj::test::random_problem(3, M, rng, 0.8, 1.5);
    traj::MincoObjective f(p.head, p.tail, M, 3.0, traj::SampledPenalty(12, {term}));
    const Eigen::VectorXd x = f.pack(p.q, p.T);
    Eigen::VectorXd g, scratch;
    f(x, g);
    EXPECT_GT(f.parts().penalty, 0.1 * f.parts().energy) << "the term must be active for the check to mean much";
    const Eigen::VectorXd numeric =
        dg::test::numeric_gradient([&](const Eigen::VectorXd& y) { return f(y, scratch); }, x);
    const Eigen::Index nq = 3 * (M - 1);
    EXPECT_LE(dg::test::relative_error(g.head(nq), numeric.head(nq)), 1e-7) << "self " << self << ": waypoints";
    EXPECT_LE(dg::test::relative_error(g.tail(M), numeric.tail(M)), 1e-7) << "self " << self << ": durations";
  }
}

TEST(Laplacian, RejectsBadInput) {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::UnitX();
  EXPECT_THROW(normalized_laplacian({}), std::invalid_argument);
  EXPECT_THROW(normalized_laplacian({x}), std::invalid_argument);
  EXPECT_THROW(normalized_laplacian({x, x, x}), std::invalid_argument) << "all coincident";
  EXPECT_NO_THROW(normalized_laplacian({x, x, o})) << "two coincident of three is a shape";
  EXPECT_THROW(normalized_laplacian({o, x, Eigen::Vector3d(NAN, 0, 0)}), std::invalid_argument);
  EXPECT_THROW(normalized_laplacian({o, x, Eigen::Vector3d(INFINITY, 0, 0)}), std::invalid_argument);

  const Points tri = {o, x, Eigen::Vector3d::UnitY()};
  const Eigen::MatrixXd L = normalized_laplacian(tri);
  EXPECT_THROW(laplacian_error(tri, 0, Eigen::MatrixXd::Identity(4, 4), nullptr), std::invalid_argument);
  EXPECT_THROW(laplacian_error(tri, -1, L, nullptr), std::invalid_argument);
  EXPECT_THROW(laplacian_error(tri, 3, L, nullptr), std::invalid_argument);
  Eigen::MatrixXd bad = L;
  bad(0, 1) = NAN;
  EXPECT_THROW(laplacian_error(tri, 0, bad, nullptr), std::invalid_argument);

  Eigen::MatrixXd still = Eigen::MatrixXd::Zero(6, 3);  // holds the origin for 10 s
  const traj::Trajectory hover(0, Eigen::VectorXd::Constant(1, 10.0), still);
  const traj::Trajectory planar(0, Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Zero(6, 2));
  EXPECT_THROW(laplacian_formation_term({hover, hover}, Eigen::MatrixXd::Identity(4, 4), 0, 0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(laplacian_formation_term({hover, hover}, L, 3, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(laplacian_formation_term({hover, traj::Trajectory()}, L, 0, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(laplacian_formation_term({hover, planar}, L, 0, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(laplacian_formation_term({hover, hover}, L, 0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(laplacian_formation_term({hover, hover}, L, 0, 0, NAN), std::invalid_argument);
  // Everyone at the origin has no shape.
  const traj::PenaltyTerm term = laplacian_formation_term({hover, hover}, L, 1, 0, 1.0);
  Eigen::Vector3d gp = o;
  double gt = 0.0;
  EXPECT_THROW(density(term, o, 1.0, gp, gt), std::invalid_argument);
}

}  // namespace
}  // namespace dg::planner
