// The DVS type against the formulas it replaced, written out here as they stood in paas.cpp,
// guidance/dvs.cpp, search.cpp and planner/terms.cpp, on random states and offsets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "formation/dvs.hpp"
#include "formation/paas.hpp"

namespace dg::formation {
namespace {

using Eigen::Vector3d;
using Vector5d = Eigen::Matrix<double, 5, 1>;

struct Random {
  std::mt19937 rng{30};
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  Vector3d vector(double half) { return {uniform(-half, half), uniform(-half, half), uniform(-half, half)}; }
  // A state the planners fly: r and alpha well away from zero, the stretch up to kMaxStretch either way.
  Dvs state() { return {vector(50.0), uniform(0.2, 8.0), std::exp(uniform(-std::log(2.5), std::log(2.5)))}; }
};

// The old slot map, as slot_world, slot_position and terms.cpp had it: s = r / r0, then the gains.
Vector3d old_slot(const Vector5d& sigma, const Vector3d& p_ic, double r0) {
  const double s = sigma(3) / r0, alpha = sigma(4);
  return sigma.head<3>() + Vector3d(alpha * s, s / alpha, 1.0).cwiseProduct(p_ic);
}

// The old slot velocity of terms.cpp's dvs_slot, x the state and dx its time derivative.
Vector3d old_slot_velocity(const Vector5d& x, const Vector5d& dx, const Vector3d& p_ic, double r0) {
  const double scale = x(3) / r0, dscale = dx(3) / r0, alpha = x(4), dalpha = dx(4);
  const Vector3d dstretch(dalpha * scale + alpha * dscale, dscale / alpha - scale * dalpha / (alpha * alpha), 0.0);
  return dx.head<3>() + dstretch.cwiseProduct(p_ic);
}

TEST(Dvs, VectorLayoutIsCentroidScaleStretch) {
  Random rnd;
  for (int trial = 0; trial < 100; ++trial) {
    const Dvs d = rnd.state();
    const Vector5d sigma = d.to_vector();
    EXPECT_EQ(sigma.head<3>(), d.p_W);
    EXPECT_EQ(sigma(3), d.r);
    EXPECT_EQ(sigma(4), d.alpha);
    const Dvs back = Dvs::from_vector(sigma);
    EXPECT_EQ(back.p_W, d.p_W);
    EXPECT_EQ(back.r, d.r);
    EXPECT_EQ(back.alpha, d.alpha);
    // A trajectory sample is a dynamic vector.
    EXPECT_EQ(Dvs::from_vector(Eigen::VectorXd(sigma)).to_vector(), sigma);
  }
  EXPECT_EQ(Dvs::kR, 3);
  EXPECT_EQ(Dvs::kAlpha, 4);
  EXPECT_EQ(Dvs::kDim, 5);
}

TEST(Dvs, SlotMatchesTheOldFormula) {
  Random rnd;
  for (int trial = 0; trial < 2000; ++trial) {
    const Dvs d = rnd.state();
    const Vector3d p_ic = rnd.vector(3.0);
    const double r0 = trial % 2 ? 1.0 : rnd.uniform(0.1, 5.0);
    const Vector3d expected = old_slot(d.to_vector(), p_ic, r0);
    // The same operations in the same order: bit for bit.
    EXPECT_EQ(d.slot(p_ic, r0), expected);
    // The other spelling, diag(alpha r / r0, r / (alpha r0), 1) (search.cpp, slot_spacing), to rounding.
    const Vector3d gain(d.alpha * d.r / r0, d.r / (d.alpha * r0), 1.0);
    EXPECT_LT((d.gain(r0) - gain).norm(), 1e-15 * gain.norm());
    EXPECT_LT((d.slot(p_ic, r0) - (d.p_W + gain.cwiseProduct(p_ic))).norm(), 1e-12);
  }
}

TEST(Dvs, SlotVelocityMatchesTheOldFormulaAndIsTheDerivative) {
  Random rnd;
  for (int trial = 0; trial < 2000; ++trial) {
    const Dvs d = rnd.state();
    const Dvs rate{rnd.vector(3.0), rnd.uniform(-1.0, 1.0), rnd.uniform(-1.0, 1.0)};
    const Vector3d p_ic = rnd.vector(3.0);
    const double r0 = trial % 2 ? 1.0 : rnd.uniform(0.1, 5.0);
    EXPECT_EQ(d.slot_velocity(rate, p_ic, r0), old_slot_velocity(d.to_vector(), rate.to_vector(), p_ic, r0));
    // Along sigma(t) = sigma + t sigma', a central difference of the slot.
    const double h = 1e-6;
    auto at = [&](double t) { return Dvs::from_vector(d.to_vector() + t * rate.to_vector()).slot(p_ic, r0); };
    const Vector3d fd = (at(h) - at(-h)) / (2 * h);
    EXPECT_LT((d.slot_velocity(rate, p_ic, r0) - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "trial " << trial;
  }
}

TEST(Dvs, SlotWorldPlacesTheSlotOnTheDvs) {
  FormationParams params;
  params.r0 = 2.0;  // not 1, so that the reference scale is not divided out unseen
  const Formation f = make_formation(builtin_shape("hexagon"), 7, params);
  Random rnd;
  for (int trial = 0; trial < 100; ++trial) {
    const Dvs d = rnd.state();
    for (const Slot& slot : f.slots) {
      EXPECT_EQ(slot_world(f, slot, DvsState{d.p_W, d.r, d.alpha}), old_slot(d.to_vector(), slot.offset, f.r0));
      // Without a scale, the formation's own.
      const Dvs own{d.p_W, f.r, d.alpha};
      EXPECT_EQ(slot_world(f, slot, DvsState{d.p_W, std::nullopt, d.alpha}),
                old_slot(own.to_vector(), slot.offset, f.r0));
    }
  }
}

TEST(Dvs, ReadFromItsTrajectory) {
  // One linear piece from sigma at rate sigma' over 2 s, starting at t0.
  Random rnd;
  const Dvs d = rnd.state(), rate{rnd.vector(1.0), 0.1, -0.2};
  const std::int64_t t0 = 1'000'000'000'000;
  Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(traj::kCoeffs, Dvs::kDim);
  coeffs.row(0) = d.to_vector().transpose();
  coeffs.row(1) = rate.to_vector().transpose();
  const traj::Trajectory t(t0, Eigen::VectorXd::Constant(1, 2.0), coeffs);
  for (const double s : {0.0, 0.5, 2.0, 3.0}) {
    const Dvs at = dvs_at(t, t0 + static_cast<std::int64_t>(s * 1e9));
    const double clamped = std::min(s, 2.0);
    EXPECT_LT((at.p_W - (d.p_W + clamped * rate.p_W)).norm(), 1e-12);
    EXPECT_NEAR(at.r, d.r + clamped * rate.r, 1e-12);
    EXPECT_NEAR(at.alpha, d.alpha + clamped * rate.alpha, 1e-12);
  }
  EXPECT_THROW(dvs_at(traj::Trajectory(), t0), std::invalid_argument);
  EXPECT_THROW(dvs_at(traj::Trajectory(t0, Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Zero(traj::kCoeffs, 3)), t0),
               std::invalid_argument);
}

}  // namespace
}  // namespace dg::formation
