#pragma once
// The DVS as the guidance plans it [paper III-B, design.md §4.2]: its MINCO head, the derivatives of its
// slot map, and the formation's slots on it. The state and the slot map are formation::Dvs
// (formation/dvs.hpp, which explains the notation); this header re-exports it.
#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "formation/dvs.hpp"
#include "formation/paas.hpp"
#include "traj/trajectory.hpp"

namespace dg::guidance {

using formation::Dvs;
using Vector5d = Dvs::Vector;                         // sigma, or one of its derivatives or gradients
using DvsHead = Eigen::Matrix<double, Dvs::kDim, 3>;  // columns sigma, sigma', sigma'' (a MINCO head/tail)
// The rows of r and alpha, for the code that works on sigma and its gradients as vectors (the optimizer).
inline constexpr int kR = Dvs::kR, kAlpha = Dvs::kAlpha;

// One xy gain g(r, alpha) of the slot map (Dvs::gain at r0 = 1) and its partial derivatives up to
// third order, which the contour-point velocity and acceleration and their gradients need. The
// optimizer places its slots with this value rather than Dvs::gain: g_y is r * (1 / alpha) here and
// r / alpha there, one ulp apart at most, and L-BFGS amplifies that ulp into a different flight, so
// the benchmarks (docs/benchmarks.md) are reproduced only with this rounding.
struct Gain {
  double value;
  double dr, da;            // first partials
  double drr, dra, daa;     // second
  double drra, draa, daaa;  // third (d^3/dr^3 vanishes for both gains)
};
Gain gain_x(double r, double alpha);  // alpha r
Gain gain_y(double r, double alpha);  // r / alpha

// The gain's first and second time derivatives along (r, alpha)(t), and their partials w.r.t.
// (r, alpha, r', alpha', r'', alpha''): contour points move with p_W' + g' c and p_W'' + g'' c.
struct GainRates {
  double d1, d2;
  Eigen::Matrix<double, 6, 1> j1, j2;
};
GainRates gain_rates(const Gain& g, double r_dot, double alpha_dot, double r_ddot, double alpha_ddot);

// sigma, sigma', sigma'' at the absolute time t_ns (clamped to the trajectory's span).
DvsHead state_at(const traj::Trajectory& dvs, std::int64_t t_ns);

// d p_i / d sigma (3 x 5) of Dvs::slot.
Eigen::Matrix<double, 3, Dvs::kDim> slot_jacobian(const Dvs& dvs, const Eigen::Vector3d& p_ic, double r0);
// All slots of the formation (in slot order), 3 x n.
Eigen::Matrix3Xd slot_positions(const formation::Formation& formation, const Dvs& dvs);
// All slots at the absolute time t_ns on a 5-D DVS trajectory (clamped to its time span).
Eigen::Matrix3Xd slot_positions(const formation::Formation& formation, const traj::Trajectory& dvs, std::int64_t t_ns);

// Where the formation is before there is a DVS: sigma (p_W, r, alpha = 1) whose undeformed slots
// best fit the agents' positions (agent id -> position) in least squares over x and y; z from the
// mean offset. Empty if no assigned agent has a position; r falls back to the formation's own when
// the positions carry no spread.
std::optional<Vector5d> fit_sigma(const formation::Formation& formation,
                                  const std::map<int, Eigen::Vector3d>& positions);

// Where the next plan starts: the last plan's state at t_ns (so the agents see no jump), or without
// one the formation fitted to the agents' positions, moving at the mean of their `velocities` (at
// rest when none are given: a mission's start; in flight: a restarted dg-guidance picks the
// formation up where the agents fly it). Empty while no position is known.
std::optional<DvsHead> plan_start(const traj::Trajectory* last, const formation::Formation& formation,
                                  const std::map<int, Eigen::Vector3d>& positions, std::int64_t t_ns,
                                  const std::map<int, Eigen::Vector3d>& velocities = {});

// The xy corners of the slots' convex hull at unit scale (offset / r0), counter-clockwise. A slot
// moves with p_W' + (g_x' c_x, g_y' c_y, 0) (likewise in acceleration), affine in its c, so the fastest
// slot is always one of these corners: the speed and acceleration limits bound every agent's slot
// exactly with a handful of points (paper eq. 11-13 samples the circumscribed sphere instead, which
// for a formation whose slots sit well inside it doubles the speed charged to a shrink).
std::vector<Eigen::Vector2d> hull_corners(const formation::Formation& formation);

// Index pairs (i < j) whose xy offsets are at most kMaxStretch * l_min apart: for any stretch in
// [1/kMaxStretch, kMaxStretch] a farther pair stays farther apart than the undeformed nearest
// distance, and a Lloyd layout has near neighbours in every direction that get closer first, so
// the spacing checks need only these O(n) pairs.
inline constexpr double kMaxStretch = 2.5;
std::vector<std::pair<int, int>> neighbour_pairs(const formation::Formation& formation);
// Smallest 3-D distance over the given slot pairs at scale r and stretch alpha; +inf without pairs.
double slot_spacing(const formation::Formation& formation, const std::vector<std::pair<int, int>>& pairs, double r,
                    double alpha);

}  // namespace dg::guidance
