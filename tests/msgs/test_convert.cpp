// Messages and algorithm types convert both ways without loss, and a converted trajectory
// evaluates to the same states as the original at the same absolute times.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "FormationShape.h"
#include "SwarmEvent.h"
#include "msgs/convert.hpp"
#include "msgs/validate.hpp"

using namespace dg;

namespace {
traj::Trajectory random_trajectory(int dims, int pieces, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0), t(0.2, 1.5);
  Eigen::VectorXd T(pieces);
  for (int i = 0; i < pieces; ++i) T(i) = t(rng);
  Eigen::MatrixXd c(traj::kCoeffs * pieces, dims);
  for (int i = 0; i < c.size(); ++i) c.data()[i] = u(rng);
  return traj::Trajectory(1797000000123456789LL, T, c);
}
}  // namespace

TEST(Convert, AgentTrajectoryRoundTripIsExact) {
  const auto t = random_trajectory(3, 7, 1);
  msg::AgentTrajectory m;
  m.header().seq(1);
  msgs::to_msg(t, 12, m);
  EXPECT_EQ(msgs::validate(m), "");
  EXPECT_EQ(m.agent(), 12);
  // The documented layout: coeffs[18 i + 3 k + d] is c_k of piece i in dimension d.
  EXPECT_EQ(m.coeffs()[18 * 2 + 3 * 4 + 1], t.coeffs()(6 * 2 + 4, 1));
  const auto back = msgs::from_msg(m);
  EXPECT_EQ(back.t0_ns(), t.t0_ns());
  EXPECT_EQ(back.durations(), t.durations());
  EXPECT_EQ(back.coeffs(), t.coeffs());
  const std::int64_t when = t.t0_ns() + 2500000000LL;
  EXPECT_EQ(back.position(back.local_time(when)), t.position(t.local_time(when)));
}

TEST(Convert, DvsTrajectoryRoundTripIsExact) {
  const auto t = random_trajectory(5, 64, 2);
  msg::DvsTrajectory m;
  m.header().seq(1);
  msgs::to_msg(t, 9, m);
  EXPECT_EQ(msgs::validate(m), "");
  EXPECT_EQ(m.assignment_seq(), 9u);
  EXPECT_EQ(m.coeffs()[30 * 63 + 5 * 5 + 4], t.coeffs()(6 * 63 + 5, 4));
  const auto back = msgs::from_msg(m);
  EXPECT_EQ(back.coeffs(), t.coeffs());
  EXPECT_EQ(back.durations(), t.durations());
}

TEST(Convert, TrajectoryThatDoesNotFitTheMessageIsRefused) {
  msg::AgentTrajectory a;
  EXPECT_THROW(msgs::to_msg(random_trajectory(5, 3, 3), 0, a), std::invalid_argument);   // wrong dimension
  EXPECT_THROW(msgs::to_msg(random_trajectory(3, 65, 4), 0, a), std::invalid_argument);  // too many pieces
}

TEST(Convert, ShapeAssignmentAndEventRoundTrip) {
  const auto shape = formation::builtin_shape("frustum");
  msg::FormationShape ms;
  ms.header().seq(1);
  msgs::to_msg(shape, ms);
  EXPECT_EQ(msgs::validate(ms), "");
  ms.width(-1.0);
  EXPECT_NE(msgs::validate(ms), "") << "a negative width is refused";
  ms.width(std::nan(""));
  EXPECT_NE(msgs::validate(ms), "") << "a non-finite width is refused";
  ms.width(3.5);
  const auto shape_back = msgs::from_msg(ms);
  ASSERT_EQ(shape_back.layers().size(), shape.layers().size());
  for (std::size_t l = 0; l < shape.layers().size(); ++l) {
    EXPECT_EQ(shape_back.layers()[l].z, shape.layers()[l].z);
    EXPECT_EQ(shape_back.layers()[l].region.outer, shape.layers()[l].region.outer);
  }

  std::vector<int> agents{4, 1, 9, 7, 2, 0, 3, 5, 6, 8, 10, 11};
  std::vector<Eigen::Vector3d> positions;
  for (int a : agents) positions.emplace_back(a, -a, 1.5);
  auto a = formation::solve_paas(shape, agents, positions);
  a.seq = 3;
  msg::FormationAssignment ma;
  ma.header().seq(1);
  msgs::to_msg(a, ma);
  EXPECT_EQ(msgs::validate(ma), "");
  const auto a_back = msgs::from_msg(ma);
  EXPECT_EQ(a_back.seq, 3u);
  EXPECT_EQ(a_back.r, a.r);
  EXPECT_EQ(a_back.l_s, a.l_s);
  ASSERT_EQ(a_back.slots.size(), a.slots.size());
  for (std::size_t i = 0; i < a.slots.size(); ++i) {
    EXPECT_EQ(a_back.slots[i].agent, a.slots[i].agent);
    EXPECT_EQ(a_back.slots[i].offset, a.slots[i].offset);
  }

  formation::SwarmEvent e{77, formation::SwarmEvent::Kind::Join, {20, 21}, {{1, 2, 3}, {4, 5, 6}}};
  msg::SwarmEvent me;
  me.header().seq(1);
  msgs::to_msg(e, me);
  EXPECT_EQ(msgs::validate(me), "");
  const auto e_back = msgs::from_msg(me);
  EXPECT_EQ(e_back.id, e.id);
  EXPECT_EQ(e_back.agents, e.agents);
  EXPECT_EQ(e_back.positions, e.positions);
}
