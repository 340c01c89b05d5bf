#include "planner/safety.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dg::planner {

Clearance measure(const traj::Trajectory& plan, std::int64_t from_ns, const DistanceFunction& distance,
                  const std::vector<traj::Trajectory>& others, double downwash, double dt) {
  if (plan.empty() || plan.dim() != 3) throw std::invalid_argument("measure: expected a non-empty 3-D plan");
  if (!(dt > 0.0)) throw std::invalid_argument("measure: dt must be positive");
  const double begin = std::clamp(plan.local_time(from_ns), 0.0, plan.duration()), end = plan.duration();
  const int n = static_cast<int>(std::ceil((end - begin) / dt));
  Clearance c;
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(begin + k * dt, end);
    const Eigen::Vector3d p = plan.position(t);
    c.speed = std::max(c.speed, plan.velocity(t).norm());
    c.accel = std::max(c.accel, plan.acceleration(t).norm());
    if (distance) c.obstacle = std::min(c.obstacle, distance(p, nullptr));
    for (const traj::Trajectory& other : others) {
      if (other.empty()) continue;
      const double t_other = other.local_time(plan.t0_ns()) + t;
      c.agents = std::min(c.agents, swarm_distance(p - motion(other, t_other).p, downwash));
    }
  }
  return c;
}

traj::Trajectory brake_trajectory(const State& state, double a_max, std::int64_t t0_ns) {
  if (!state.p.allFinite() || !state.v.allFinite() || !state.a.allFinite())
    throw std::invalid_argument("brake_trajectory: non-finite state");
  if (!(a_max > 0.0) || !std::isfinite(a_max)) throw std::invalid_argument("brake_trajectory: a_max must be positive");
  constexpr double kHover = 1.0;  // s
  const double speed = state.v.norm(), t_stop = speed / a_max;
  const Eigen::Vector3d stop = state.p + (0.5 * t_stop) * state.v;  // v^2 / (2 a_max) along v
  const bool moving = t_stop > 1e-6;
  Eigen::VectorXd durations(moving ? 2 : 1);
  Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(traj::kCoeffs * durations.size(), 3);
  if (moving) {
    durations(0) = t_stop;
    coeffs.row(0) = state.p.transpose();
    coeffs.row(1) = state.v.transpose();
    coeffs.row(2) = (-0.5 * a_max / speed) * state.v.transpose();
  }
  durations(durations.size() - 1) = kHover;
  coeffs.row(traj::kCoeffs * (durations.size() - 1)) = (moving ? stop : state.p).transpose();
  return traj::Trajectory(t0_ns, durations, coeffs);
}

}  // namespace dg::planner
