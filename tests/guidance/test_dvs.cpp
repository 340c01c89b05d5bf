// The DVS geometry and the optimizer's objective: gradients exact against finite differences.
#include <gtest/gtest.h>

#include <random>

#include "params/params.hpp"
#include "support/gradient.hpp"
#include "formation/paas.hpp"
#include "guidance/dvs.hpp"
#include "guidance/environment.hpp"
#include "guidance/optimizer.hpp"
#include "sim/world.hpp"

namespace dg::guidance {
namespace {

formation::Assignment hexagon() {
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < 7; ++i) {
    ids.push_back(i);
    at.emplace_back(0.5 * i, 0.0, 1.5);
  }
  return formation::solve_paas(formation::builtin_shape("hexagon"), ids, at);
}

TEST(Dvs, SlotJacobianIsExact) {
  const formation::Assignment a = hexagon();
  const Vector5d sigma = Dvs{{1.0, -2.0, 1.5}, 1.3, 0.7}.to_vector();
  for (const formation::Slot& slot : a.slots) {
    const Eigen::Matrix<double, 3, Dvs::kDim> J = slot_jacobian(Dvs::from_vector(sigma), slot.offset, a.r0);
    for (int d = 0; d < Dvs::kDim; ++d) {
      const Vector5d h = 1e-6 * Vector5d::Unit(d);
      const Eigen::Vector3d fd =
          (Dvs::from_vector(sigma + h).slot(slot.offset, a.r0) - Dvs::from_vector(sigma - h).slot(slot.offset, a.r0)) /
          2e-6;
      EXPECT_LT((J.col(d) - fd).norm(), 1e-8) << "dimension " << d;
    }
  }
}

// The optimizer's gains and their partials are those of the slot map everyone else uses.
TEST(Dvs, GainTablesAreThoseOfTheSlotMap) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.3, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double r = u(rng), alpha = u(rng), h = 1e-6;
    auto gain = [](double r_, double alpha_) { return Dvs{Eigen::Vector3d::Zero(), r_, alpha_}.gain(1.0); };
    const Eigen::Vector3d d_r = (gain(r + h, alpha) - gain(r - h, alpha)) / (2 * h);
    const Eigen::Vector3d d_a = (gain(r, alpha + h) - gain(r, alpha - h)) / (2 * h);
    const Gain gx = gain_x(r, alpha), gy = gain_y(r, alpha);
    EXPECT_NEAR(gx.value, gain(r, alpha).x(), 1e-15 * gx.value);  // to the last bit's rounding
    EXPECT_NEAR(gy.value, gain(r, alpha).y(), 1e-15 * gy.value);
    EXPECT_NEAR(gx.dr, d_r.x(), 1e-7);
    EXPECT_NEAR(gx.da, d_a.x(), 1e-7);
    EXPECT_NEAR(gy.dr, d_r.y(), 1e-7);
    EXPECT_NEAR(gy.da, d_a.y(), 1e-7);
  }
}

// The speed limit is charged at the hull's corners only: that must bound every slot's velocity for
// any deformation rate, and the corners must be slots.
TEST(Dvs, HullCornersBoundEverySlotsSpeed) {
  const formation::Assignment a = hexagon();
  const std::vector<Eigen::Vector2d> corners = hull_corners(a);
  ASSERT_GE(corners.size(), 3u);
  EXPECT_LT(corners.size(), a.slots.size());  // the centre slot is inside
  for (const Eigen::Vector2d& c : corners) {
    bool is_slot = false;
    for (const formation::Slot& slot : a.slots) is_slot = is_slot || (slot.offset.head<2>() / a.r0 - c).norm() < 1e-12;
    EXPECT_TRUE(is_slot);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double r = 1.0 + 0.5 * (u(rng) + 1.0), alpha = 1.0 + 0.4 * u(rng);
    const Eigen::Vector3d v_W(u(rng), u(rng), u(rng));
    const GainRates rx = gain_rates(gain_x(r, alpha), u(rng), u(rng), 0.0, 0.0);
    const GainRates ry = gain_rates(gain_y(r, alpha), u(rng), u(rng), 0.0, 0.0);
    auto speed = [&](const Eigen::Vector2d& c) {
      return (v_W + Eigen::Vector3d(rx.d1 * c.x(), ry.d1 * c.y(), 0.0)).norm();
    };
    double corner_max = 0.0, slot_max = 0.0;
    for (const Eigen::Vector2d& c : corners) corner_max = std::max(corner_max, speed(c));
    for (const formation::Slot& slot : a.slots) slot_max = std::max(slot_max, speed(slot.offset.head<2>() / a.r0));
    EXPECT_NEAR(corner_max, slot_max, 1e-12);
  }
}

TEST(Dvs, WidthScaleAndSpacing) {
  const formation::Assignment a = hexagon();
  const double r = formation::scale_for_width(a, 3.5);
  const Eigen::Matrix3Xd p = slot_positions(a, Dvs{Eigen::Vector3d::Zero(), r, 1.0});
  EXPECT_NEAR(p.row(1).maxCoeff() - p.row(1).minCoeff(), 3.5, 1e-9);
  // At the assignment's own scale the neighbour pairs see exactly the PAAS spacing.
  EXPECT_NEAR(slot_spacing(a, neighbour_pairs(a), a.r, 1.0), formation::min_spacing(a), 1e-9);
}

// A restarted dg-guidance has no plan of its own and the crashed one's died with its writer: it
// must pick the formation up where the agents fly it, moving, or the DVS would brake under them.
TEST(Dvs, PlanStartPicksUpTheFormationTheAgentsFly) {
  const formation::Assignment a = hexagon();
  const Dvs flown{Eigen::Vector3d(3.0, -1.0, 1.5), 1.2 * a.r, 1.0};
  const Eigen::Matrix3Xd p = slot_positions(a, flown);
  const Eigen::Vector3d v(1.5, 0.2, 0.0);
  std::map<int, Eigen::Vector3d> positions, velocities;
  for (std::size_t i = 0; i < a.slots.size(); ++i) {
    positions[a.slots[i].agent] = p.col(Eigen::Index(i));
    velocities[a.slots[i].agent] = v;
  }
  const auto head = plan_start(nullptr, a, positions, 0, velocities);
  ASSERT_TRUE(head);
  EXPECT_LT((head->col(0) - flown.to_vector()).norm(), 1e-9);
  EXPECT_LT((head->col(1).head<3>() - v).norm(), 1e-12);
  EXPECT_EQ(head->col(2).norm(), 0.0);
  EXPECT_EQ(plan_start(nullptr, a, positions, 0)->col(1).norm(), 0.0) << "at the start the swarm hovers";
  EXPECT_FALSE(plan_start(nullptr, a, {}, 0, velocities)) << "no position, no start";
}

void expect_exact_gradient(DvsObjective& f, const Eigen::VectorXd& x) {
  Eigen::VectorXd g(x.size()), scratch(x.size());
  ASSERT_TRUE(std::isfinite(f(x, g)));
  EXPECT_GT(f.parts().penalty, 1.0);  // the penalties really are active
  const Eigen::VectorXd fd =
      dg::test::numeric_gradient([&](const Eigen::VectorXd& y) { return f(y, scratch); }, x, 1e-5);
  EXPECT_LT((g - fd).norm() / fd.norm(), 1e-5) << "analytic " << g.transpose() << "\nnumeric  " << fd.transpose();
}

// Every penalty active: contour speed and acceleration above the limits, a stretch and scale that
// break the spacing and the bounds, and slots inside the gap wall.
TEST(DvsObjective, GradientMatchesFiniteDifferences) {
  const formation::Assignment a = hexagon();
  sim::World world(Eigen::AlignedBox3d(Eigen::Vector3d(-20, -10, 0), Eigen::Vector3d(20, 10, 4)));
  world.add(sim::GapWall{0.0, 1.2, 0.4, 0.0});
  const WorldEnvironment env(world);
  DvsHead head = DvsHead::Zero(), tail = DvsHead::Zero();
  head.col(0) = Dvs{{-1.5, 0.1, 1.5}, a.r, 1.0}.to_vector();
  head.col(1) = Dvs{{3.0, 0.5, 0.0}, 0.8, -1.0}.to_vector();
  head.col(2) = Dvs{{2.0, 0.0, 1.0}, 0.5, 0.5}.to_vector();
  tail.col(0) = Dvs{{1.5, -0.1, 1.6}, 0.8 * a.r, 0.45}.to_vector();
  DvsLimits limits;
  limits.v_max = 1.5;
  limits.a_max = 2.0;
  limits.r_min = 0.9 * a.r;
  limits.r_max = 1.1 * a.r;
  limits.alpha_min = 0.6;
  limits.alpha_max = 1.5;
  limits.l_s = a.l_s;
  limits.clearance = 0.3;
  OptimizerParams params = dg::params::defaults().guidance.optimizer;
  params.w_energy << 1.0, 1.0, 1.0, 4.0, 9.0;
  params.samples_per_piece = 6;
  const int M = 3;
  DvsObjective f(head, tail, M, limits, a, &env, params);
  Eigen::MatrixXd q(5, M - 1);
  q.col(0) = Dvs{{-0.5, 0.05, 1.5}, 0.7 * a.r, 0.5}.to_vector();
  q.col(1) = Dvs{{0.3, 0.0, 1.55}, 0.75 * a.r, 2.0}.to_vector();
  expect_exact_gradient(f, f.pack(q, Eigen::Vector3d(0.6, 0.5, 0.7)));
}

// The pull to a shape alone (free space, slow, within every bound): against the penalties above its
// share of the gradient would hide below the tolerance.
TEST(DvsObjective, ShapePullGradientMatchesFiniteDifferences) {
  const formation::Assignment a = hexagon();
  DvsHead head = DvsHead::Zero(), tail = DvsHead::Zero();
  head.col(0) = Dvs{{0.0, 0.0, 1.5}, a.r, 1.0}.to_vector();
  tail.col(0) = Dvs{{3.0, 0.0, 1.5}, a.r, 1.0}.to_vector();
  DvsLimits limits;
  limits.shape = Eigen::Vector2d(0.8 * a.r, 1.2);
  const int M = 3;
  DvsObjective f(head, tail, M, limits, a, nullptr, dg::params::defaults().guidance.optimizer);
  Eigen::MatrixXd q(5, M - 1);
  q.col(0) = Dvs{{1.0, 0.1, 1.5}, 0.9 * a.r, 1.1}.to_vector();
  q.col(1) = Dvs{{2.0, -0.1, 1.5}, 1.1 * a.r, 0.9}.to_vector();
  expect_exact_gradient(f, f.pack(q, Eigen::Vector3d(2.0, 2.5, 2.0)));
}

TEST(DvsObjective, TrajectoryIsInSigmaUnitsAndMeetsBoundaryStates) {
  const formation::Assignment a = hexagon();
  DvsHead head = DvsHead::Zero(), tail = DvsHead::Zero();
  head.col(0) = Dvs{{0, 0, 1.5}, a.r, 1.0}.to_vector();
  head.col(1) = Dvs{{1, 0, 0}, 0.1, 0.0}.to_vector();
  tail.col(0) = Dvs{{5, 1, 1.5}, 0.8 * a.r, 0.6}.to_vector();
  OptimizerParams params = dg::params::defaults().guidance.optimizer;
  params.w_energy << 1.0, 1.0, 1.0, 25.0, 16.0;
  DvsObjective f(head, tail, 3, DvsLimits{}, a, nullptr, params);
  const traj::Trajectory t = f.trajectory(f.pack(Eigen::MatrixXd::Zero(5, 2), Eigen::Vector3d(1, 1, 1)), 42);
  EXPECT_EQ(t.t0_ns(), 42);
  EXPECT_LT((state_at(t, 42) - head).norm(), 1e-9);
  EXPECT_LT((t.position(t.duration()) - tail.col(0)).norm(), 1e-9);
}

}  // namespace
}  // namespace dg::guidance

namespace dg::guidance {
// Agents flying the slots of a known DVS state give that state back.
TEST(FitSigma, RecoversCentroidAndScaleFromSlotPositions) {
  std::vector<int> ids{0, 1, 2, 3, 4, 5, 6};
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < 7; ++i) at.emplace_back(0.3 * i, 0.0, 1.5);
  const formation::Assignment a = formation::solve_paas(formation::builtin_shape("hexagon"), ids, at);
  const Dvs truth{{-4.0, 2.0, 1.5}, 1.7 * a.r, 1.0};
  const Eigen::Matrix3Xd slots = slot_positions(a, truth);
  std::map<int, Eigen::Vector3d> positions;
  for (std::size_t i = 0; i < a.slots.size(); ++i) positions[a.slots[i].agent] = slots.col(Eigen::Index(i));
  const auto fit = fit_sigma(a, positions);
  ASSERT_TRUE(fit);
  EXPECT_LT((*fit - truth.to_vector()).norm(), 1e-9);
  EXPECT_FALSE(fit_sigma(a, {}));
}
}  // namespace dg::guidance
