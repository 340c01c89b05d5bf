#include "planner/terms.hpp"
#include "planner/swarm_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../traj/support.hpp"
#include "support/gradient.hpp"
#include "support.hpp"
#include "traj/objective.hpp"

namespace dg::planner {
namespace {

using test::at;

// A slot on a helix: exercises dP/dt through both the slot position and its velocity.
SlotFunction helix_slot() {
  return [](std::int64_t epoch_ns, double t) {
    const double s = 1e-9 * static_cast<double>(epoch_ns - at(0.0)) + t;
    return Motion{Eigen::Vector3d(2.0 * std::cos(0.8 * s), 2.0 * std::sin(0.8 * s), 0.4 * s),
                  Eigen::Vector3d(-1.6 * std::sin(0.8 * s), 1.6 * std::cos(0.8 * s), 0.4)};
  };
}

// A ball of radius R at c: exact signed distance with a smooth gradient away from c.
DistanceFunction ball(const Eigen::Vector3d& c, double R) {
  return [c, R](const Eigen::Vector3d& p, Eigen::Vector3d* g) {
    if (g) *g = (p - c).normalized();
    return (p - c).norm() - R;
  };
}

// Another agent's plan on its own clock, started 0.37 s before ours and lasting past our end, so its
// kinematics are smooth over every sample time the finite differences visit.
traj::Trajectory other_agent(std::mt19937& rng, std::int64_t our_t0) {
  const traj::test::Problem p = traj::test::random_problem(3, 6, rng, 2.0, 3.0);
  traj::Minco minco(p.head, p.tail, 6);
  minco.set_parameters(p.q, p.T);
  return minco.trajectory(our_t0 - 370'000'000);
}

// The full agent objective (energy + rho T + terms) over x = [q, tau] against fourth-order finite
// differences, for each term alone (so none hides an error in another) and all together, on the
// mission clock's real magnitude.
TEST(PlannerTerms, GradientsMatchFiniteDifferences) {
  std::mt19937 rng(7);
  const std::int64_t t0 = at(3.25);
  const traj::PenaltyTerm dynamics = traj::dynamic_limits(1.0, 2.0, 50.0, 5.0);
  const traj::PenaltyTerm formation = formation_term(helix_slot(), t0, 300.0, 0.7);
  const traj::PenaltyTerm obstacle = obstacle_term(ball(Eigen::Vector3d(0.5, -0.5, 0.2), 1.0), 3.5, 200.0);
  const SwarmIndex others({other_agent(rng, t0), traj::Trajectory()}, t0);
  const traj::PenaltyTerm swarm = swarm_term(others, -1, t0, 4.0, 2.0, 0.5);
  const std::vector<std::pair<const char*, std::vector<traj::PenaltyTerm>>> cases = {
      {"dynamics", {dynamics}},
      {"formation", {formation}},
      {"obstacle", {obstacle}},
      {"swarm", {swarm}},
      {"all", {dynamics, formation, obstacle, swarm}}};
  for (const auto& [name, terms] : cases) {
    const int M = 5;
    const traj::test::Problem p = traj::test::random_problem(3, M, rng, 0.8, 1.5);
    traj::MincoObjective f(p.head, p.tail, M, 3.0, traj::SampledPenalty(12, terms));
    const Eigen::VectorXd x = f.pack(p.q, p.T);
    Eigen::VectorXd g, scratch;
    f(x, g);
    EXPECT_GT(f.parts().penalty, 0.1 * f.parts().energy)
        << name << ": the term must be active for the check to mean much";
    const Eigen::VectorXd numeric =
        dg::test::numeric_gradient([&](const Eigen::VectorXd& y) { return f(y, scratch); }, x);
    const Eigen::Index nq = 3 * (M - 1);
    EXPECT_LE(dg::test::relative_error(g.head(nq), numeric.head(nq)), 1e-6) << name << ": waypoints";
    EXPECT_LE(dg::test::relative_error(g.tail(M), numeric.tail(M)), 1e-6) << name << ": durations";
  }
}

// The terms vanish where their constraint holds, and the swarm term measures in the downwash metric.
TEST(PlannerTerms, ActiveOnlyWhenViolatedInDownwashMetric) {
  const Eigen::Vector3d p = Eigen::Vector3d::Zero(), z = Eigen::Vector3d::Zero();
  Eigen::Vector3d gp = z, gv = z, ga = z, gj = z;
  const traj::Sample s{0.0, 0, 0, p, z, z, z};
  traj::SampleGrad g{gp, gv, ga, gj, 0.0};
  EXPECT_EQ(obstacle_term(ball(Eigen::Vector3d(3.0, 0, 0), 1.0), 1.5, 1e3)(s, g), 0.0);
  Eigen::MatrixXd hover = Eigen::MatrixXd::Zero(6, 3);
  hover(0, 2) = 1.5;
  const traj::Trajectory above(at(0.0), Eigen::VectorXd::Constant(1, 10.0), hover);
  const SwarmIndex one({above}, at(0.0));
  EXPECT_EQ(swarm_term(one, -1, at(0.0), 0.7, 2.0, 1.0)(s, g), 0.0);
  EXPECT_TRUE(gp.isZero());
  // 1.5 m straight above is 0.75 m in the downwash metric: inside a 1 m clearance although 1.5 m
  // away, and the gradient pushes down, away from the other agent.
  EXPECT_GT(swarm_term(one, -1, at(0.0), 1.0, 2.0, 1.0)(s, g), 0.0);
  EXPECT_GT(gp.z(), 0.0);
  EXPECT_NEAR(swarm_distance(Eigen::Vector3d(0, 0, 1.5), 2.0), 0.75, 1e-15);
  EXPECT_NEAR(swarm_distance(Eigen::Vector3d(0.3, 0.4, 0), 2.0), 0.5, 1e-15);
}

// The slot on a DVS trajectory: the deformation formula, and a velocity that is its exact derivative
// (what J_f's time gradient relies on).
TEST(DvsSlot, PositionFollowsDeformationAndVelocityIsItsDerivative) {
  std::mt19937 rng(9);
  traj::test::Problem p = traj::test::random_problem(5, 4, rng);
  for (Eigen::MatrixXd* m : {&p.head, &p.tail}) m->row(4) = Eigen::RowVector3d(1.2, 0.1, 0.0);  // alpha > 0
  p.q.row(4).setConstant(1.3);
  traj::Minco minco(p.head, p.tail, 4);
  minco.set_parameters(p.q, p.T);
  const traj::Trajectory dvs = minco.trajectory(at(5.0));
  const Eigen::Vector3d p_ic(0.7, -0.4, 0.3);
  const SlotFunction slot = dvs_slot(dvs, p_ic, 2.0);
  for (double t : {0.3, 1.7, 2.9}) {
    const Eigen::VectorXd x = dvs.position(t);
    const double s = x(3) / 2.0, alpha = x(4);
    const Motion m = slot(at(5.0), t);
    EXPECT_LE((m.p - (x.head<3>() + Eigen::Vector3d(alpha * s * p_ic.x(), s / alpha * p_ic.y(), p_ic.z()))).norm(),
              1e-12);
    const double h = 1e-5;
    const Eigen::Vector3d numeric = (slot(at(5.0), t + h).p - slot(at(5.0), t - h).p) / (2 * h);
    EXPECT_LE((m.v - numeric).norm(), 1e-7 * std::max(1.0, m.v.norm())) << t;
  }
  EXPECT_TRUE(slot(at(5.0), dvs.duration() + 1.0).v.isZero()) << "held past the end";
  EXPECT_THROW(dvs_slot(traj::Trajectory(0, Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Zero(6, 3)), p_ic, 1.0),
               std::invalid_argument);
  EXPECT_THROW(dvs_slot(dvs, p_ic, 0.0), std::invalid_argument);
}

TEST(PlannerTerms, SpeedBoundHoldsEverywhere) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int M = 1 + trial % 4;
    Eigen::MatrixXd c(traj::kCoeffs * M, 3);
    for (Eigen::Index i = 0; i < c.size(); ++i) c(i) = u(rng);
    const traj::Trajectory t(0, Eigen::VectorXd::Constant(M, 0.7), c);
    const double bound = speed_bound(t);
    double sampled = 0.0;
    for (double s = -0.5; s <= t.duration() + 0.5; s += 1e-3) sampled = std::max(sampled, motion(t, s).v.norm());
    EXPECT_GE(bound, sampled);
    EXPECT_LT(bound, 50.0 * sampled) << "a bound too loose skips nothing";
  }
}

TEST(PlannerTerms, RejectsBadInput) {
  EXPECT_THROW(formation_term(SlotFunction(), 0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(formation_term(helix_slot(), 0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(obstacle_term(DistanceFunction(), 0.3, 1.0), std::invalid_argument);
  EXPECT_THROW(swarm_term(SwarmIndex(), -1, 0, 0.4, 0.5, 1.0), std::invalid_argument) << "downwash < 1 would shrink z";
  const traj::Trajectory planar(0, Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Zero(6, 2));
  EXPECT_THROW(SwarmIndex({planar}, 0), std::invalid_argument);
  EXPECT_THROW(motion(traj::Trajectory(), 0.0), std::invalid_argument);
  EXPECT_THROW(slot_of(planar), std::invalid_argument);
}

}  // namespace
}  // namespace dg::planner
