#pragma once
// The objective both planners hand to L-BFGS [paper III-C/D]: over the decision vector
//   x = [q (D x (M-1), column-major: q_1, q_2, ...), tau (M)],   T_i = time_from_tau(tau_i),
// cost = jerk energy + time_weight * sum T + sampled penalties, with its exact gradient.
//
//   MincoObjectiveN<3> f(head, tail, M, time_weight, SampledPenalty(16, {dynamic_limits(...)}));
//   Eigen::VectorXd x = f.pack(q0, T0);
//   LbfgsResult r = minimize(std::ref(f), x);
//   Trajectory traj = f.trajectory(x, t0_ns);
#include <Eigen/Core>

#include <cstdint>

#include "traj/minco.hpp"
#include "traj/penalty.hpp"
#include "traj/trajectory.hpp"

namespace dg::traj {

// Dim as for MincoN: 3 for the agents, 5 for the DVS, Eigen::Dynamic for any D (MincoObjective).
template <int Dim>
class MincoObjectiveN {
 public:
  struct Parts {  // the cost of the last evaluation, by source
    double energy = 0.0, time = 0.0, penalty = 0.0;
  };

  // head, tail: D x 3 (p, v, a). sample_t0: absolute time of the trajectory start on the clock the
  // penalty terms use (seconds; e.g. 0 for "time since this trajectory starts"). Throws
  // std::invalid_argument on bad sizes, pieces < 1 or a negative or non-finite time_weight.
  MincoObjectiveN(const Eigen::Ref<const Eigen::MatrixXd>& head, const Eigen::Ref<const Eigen::MatrixXd>& tail,
                  int pieces, double time_weight, SampledPenalty penalty = SampledPenalty(), double sample_t0 = 0.0);

  int dim() const { return minco_.dim(); }
  int pieces() const { return minco_.pieces(); }
  Eigen::Index size() const { return static_cast<Eigen::Index>(dim()) * (pieces() - 1) + pieces(); }

  // Cost and gradient g (resized to size()). A non-finite x or a duration that under/overflows
  // returns NaN, so a line search backs off instead of aborting; wrong sizes throw.
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g);
  const Parts& parts() const { return parts_; }

  // x from waypoints (D x (M-1)) and durations (M, > 0), and back.
  Eigen::VectorXd pack(const Eigen::MatrixXd& q, const Eigen::VectorXd& T) const;
  Eigen::MatrixXd waypoints(const Eigen::VectorXd& x) const;
  Eigen::VectorXd durations(const Eigen::VectorXd& x) const;
  // The trajectory of x, stamped with t0_ns.
  Trajectory trajectory(const Eigen::VectorXd& x, std::int64_t t0_ns);

 private:
  void check_size(const Eigen::VectorXd& x) const;

  MincoN<Dim> minco_;
  double time_weight_;  // rho / w_T
  SampledPenalty penalty_;
  double sample_t0_;
  Parts parts_;
  Eigen::VectorXd T_, gT_, gT_total_;  // buffers reused between evaluations
  typename MincoN<Dim>::Coeffs gc_;
  typename MincoN<Dim>::Waypoints gq_;
};

using MincoObjective = MincoObjectiveN<Eigen::Dynamic>;

extern template class MincoObjectiveN<Eigen::Dynamic>;
extern template class MincoObjectiveN<3>;
extern template class MincoObjectiveN<5>;

}  // namespace dg::traj
