#include <gtest/gtest.h>

#include "formation/paas_host.hpp"

namespace {

using dg::formation::PaasHost;
using dg::formation::SwarmEvent;
using Eigen::Vector3d;

constexpr std::int64_t kS = 1'000'000'000;

dg::traj::Trajectory hover(const Vector3d& p, std::int64_t t0) {
  Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(dg::traj::kCoeffs, 3);
  coeffs.row(0) = p.transpose();
  return {t0, Eigen::VectorXd::Constant(1, 10.0), coeffs};
}

SwarmEvent join(std::uint64_t id, std::vector<int> agents) {
  SwarmEvent e{id, SwarmEvent::Kind::Join, std::move(agents), {}, ""};
  for (std::size_t i = 0; i < e.agents.size(); ++i) e.positions.emplace_back(2.0 * static_cast<double>(i), 0, 1.5);
  return e;
}

TEST(PaasHost, ANewAssignmentOnlyAfterAChangeAndEventsWaitForAShape) {
  PaasHost host(std::nullopt, {}, 1.25);
  EXPECT_FALSE(host.on_event(join(1, {0, 1, 2})));  // no shape yet: dropped
  EXPECT_EQ(host.step(0), nullptr);
  host.on_shape(dg::formation::builtin_shape("triangle"), 0.0);
  EXPECT_TRUE(host.on_event(join(2, {0, 1, 2})));
  const dg::formation::Assignment* a = host.step(0);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->slots.size(), 3u);
  EXPECT_EQ(host.step(kS), nullptr);          // nothing changed since
  EXPECT_FALSE(host.on_event(join(2, {3})));  // an event id seen before
  EXPECT_EQ(host.step(kS), nullptr);
}

TEST(PaasHost, ASilentOrLostMemberIsAnnouncedOnceAndOthersAreNot) {
  PaasHost host(dg::formation::builtin_shape("triangle"), {}, 1.25);
  host.on_event(join(1, {0, 1, 2}));
  for (int id : {0, 1, 2, 9}) host.on_trajectory(id, hover(Vector3d(id, 0, 1.5), 0), 0);  // 9 is no member
  host.on_trajectory(0, hover(Vector3d(0, 0, 1.5), kS), kS);
  host.on_trajectory(1, hover(Vector3d(1, 0, 1.5), kS), kS);
  EXPECT_TRUE(host.silent(kS).empty());
  EXPECT_EQ(host.silent(kS + kS / 2), (std::vector<int>{2}));  // 1.5 s since its last plan
  EXPECT_TRUE(host.silent(kS + kS / 2).empty());
  host.on_lost(1);
  EXPECT_EQ(host.silent(kS + kS / 2), (std::vector<int>{1}));
}

}  // namespace
