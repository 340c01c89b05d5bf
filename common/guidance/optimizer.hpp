#pragma once
// DVS trajectory optimization [paper III-C, design.md §4.4]: MINCO s = 3 in sigma = (p_W, r, alpha),
// piece durations through the smooth positive map, solved by L-BFGS. Cost:
//   sum_d w_d * integral(sigma_d''')^2 + w_T * T
//   + sampled penalties: slot speed and acceleration <= v_max, a_max at the slots' hull corners
//     (paper eq. 11-13 takes the circumscribed sphere's contour points; dvs.hpp hull_corners),
//     r and alpha within bounds, deformed slot spacing >= l_s, slot clearance >= the given value.
// Per-dimension jerk weights are implemented by optimizing the scaled state sqrt(w_d) sigma_d,
// whose plain MINCO energy is the weighted one; the penalties undo the scaling.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "formation/paas.hpp"
#include "guidance/dvs.hpp"
#include "guidance/environment.hpp"
#include "traj/lbfgs.hpp"
#include "traj/objective.hpp"
#include "traj/trajectory.hpp"

namespace dg::guidance {

// The inequality constraints, in the values the penalties enforce (callers add their own slack).
struct DvsLimits {
  double v_max = 2.0, a_max = 7.0;  // contour points
  double r_min = 0.0, r_max = 1e9;  // scale bounds
  double alpha_min = 1.0 / kMaxStretch, alpha_max = kMaxStretch;
  double l_s = 0.0;        // slot spacing (0: unchecked)
  double clearance = 0.0;  // slot distance to obstacles (used only with an environment)
  // The shape (r, alpha) the DVS is pulled towards all along, by w_shape ((r / r* - 1)^2 + (alpha - alpha*)^2);
  // none: no pull.
  std::optional<Eigen::Vector2d> shape;
};

struct OptimizerParams {
  Vector5d w_energy;  // jerk weight per dimension
  double w_time;      // w_T
  int samples_per_piece;
  double w_dynamics, w_bounds, w_spacing, w_clearance;
  double w_shape;  // of the pull to DvsLimits::shape
  traj::LbfgsParams lbfgs;
};

// The problem, with [q, tau] as decision vector exactly like traj::MincoObjectiveN (q in sigma units).
class DvsObjective {
 public:
  // head, tail: sigma and its first two derivatives. The formation and the environment must outlive
  // the objective; env may be null (free space). Throws std::invalid_argument on bad sizes/values.
  DvsObjective(const DvsHead& head, const DvsHead& tail, int pieces, const DvsLimits& limits,
               const formation::Formation& formation, const Environment* env, const OptimizerParams& params);

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) { return minco_(x, g); }
  Eigen::Index size() const { return minco_.size(); }
  Eigen::VectorXd pack(const Eigen::MatrixXd& q, const Eigen::VectorXd& T) const;
  traj::Trajectory trajectory(const Eigen::VectorXd& x, std::int64_t t0_ns);
  const traj::MincoObjectiveN<Dvs::kDim>::Parts& parts() const { return minco_.parts(); }

  struct Context;  // the penalty's data, shared with the term held by the MINCO objective

 private:
  Vector5d scale_;  // sqrt(w_energy)
  std::shared_ptr<const Context> context_;
  traj::MincoObjectiveN<Dvs::kDim> minco_;
};

struct DvsSolution {
  traj::Trajectory trajectory;  // 5-D, sigma units
  traj::LbfgsResult result;
};

// Minimizes from the initial waypoints q0 (5 x (M-1)) and durations T0 (M); the trajectory is
// stamped t0_ns.
DvsSolution optimize_dvs(const DvsHead& head, const DvsHead& tail, const Eigen::MatrixXd& q0, const Eigen::VectorXd& T0,
                         const DvsLimits& limits, const formation::Formation& formation, const Environment* env,
                         const OptimizerParams& params, std::int64_t t0_ns);

}  // namespace dg::guidance
