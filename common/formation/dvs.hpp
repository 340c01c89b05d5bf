#pragma once
// The deformable virtual structure (DVS) [paper III-B, design.md §4.2]: the body the guidance plans and
// whose slots the agents fly. Its state sigma = (p_W, r, alpha) is
//   p_W    the centroid of the slots (world frame, m; paas.hpp),
//   r      the DVS scale: the formation's circumscribed radius (m),
//   alpha  the affine stretch (> 0; 1 is undeformed): x grows by alpha while y shrinks by it.
// A slot with undeformed offset p_ic, given at the reference scale r0 (paas.hpp), sits at
//   p_i = p_W + diag(alpha r / r0, r / (alpha r0), 1) p_ic,
// so scale and stretch act on x and y only and the layer heights (downwash) never change.
//
// Why in formation and not guidance: PAAS (formation) places its slots on the flying DVS, and it sits
// below guidance and planner, which use the DVS too. Living in the lowest library that needs it, the
// slot map has one definition and no library depends on one above it.
//
// A DVS trajectory is 5-D and carries sigma in the layout of to_vector(); dvs_at reads it back.
#include <Eigen/Core>

#include <cstdint>

#include "traj/trajectory.hpp"

namespace dg::formation {

struct Dvs {
  static constexpr int kDim = 5;            // sigma's size, the DVS trajectory's dimension
  static constexpr int kR = 3, kAlpha = 4;  // rows of r and alpha in sigma; p_W is rows 0-2
  using Vector = Eigen::Matrix<double, kDim, 1>;

  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double r = 0.0;
  double alpha = 1.0;

  // A template, not an Eigen::Ref, so that the optimizer's fixed-size expressions are read in place.
  template <typename Derived>
  static Dvs from_vector(const Eigen::MatrixBase<Derived>& sigma) {
    eigen_assert(sigma.size() == kDim);
    return {sigma.template head<3>(), sigma(kR), sigma(kAlpha)};
  }
  Vector to_vector() const {
    Vector sigma;
    sigma << p_W, r, alpha;
    return sigma;
  }

  // The diagonal of the slot map, diag(alpha r / r0, r / (alpha r0), 1).
  Eigen::Vector3d gain(double r0) const {
    const double s = r / r0;
    return {alpha * s, s / alpha, 1.0};
  }
  // p_i of the slot p_ic.
  Eigen::Vector3d slot(const Eigen::Vector3d& p_ic, double r0) const { return p_W + gain(r0).cwiseProduct(p_ic); }
  // d p_i / dt while the state moves at `rate` (sigma' in the same layout): the exact derivative of
  // slot(), which the formation term's gradient through the durations relies on.
  Eigen::Vector3d slot_velocity(const Dvs& rate, const Eigen::Vector3d& p_ic, double r0) const {
    const double s = r / r0, ds = rate.r / r0;
    const Eigen::Vector3d dgain(rate.alpha * s + alpha * ds, ds / alpha - s * rate.alpha / (alpha * alpha), 0.0);
    return rate.p_W + dgain.cwiseProduct(p_ic);
  }
};

// The state on a DVS trajectory at the absolute time t_ns, clamped to its span. Throws
// std::invalid_argument unless the trajectory is 5-D and non-empty.
Dvs dvs_at(const traj::Trajectory& dvs, std::int64_t t_ns);

}  // namespace dg::formation
