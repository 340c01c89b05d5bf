#include "planner/safety.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace dg::planner {

namespace {

// s of hover a plan ends with where evaluating past its end must hold still.
constexpr double kHoverPiece = 1.0;

// The sample times of measure(): every dt from max(from, t0) for `window` seconds or to the end of
// the plan, and the last.
struct Samples {
  Samples(const traj::Trajectory& plan, std::int64_t from_ns, double dt_,
          double window = std::numeric_limits<double>::infinity())
      : begin(std::clamp(plan.local_time(from_ns), 0.0, plan.duration())),
        end(std::min(plan.duration(), begin + window)),
        dt(dt_),
        last(static_cast<int>(std::ceil((end - begin) / dt))) {}
  double t(int k) const { return std::min(begin + k * dt, end); }
  double begin, end, dt;
  int last;  // samples 0 … last
};

// Visits the pair's swarm distances at the samples, visit(k, distance), a block of kBlock at a time:
// first the middle one, then — unless skip(middle, slack) says no sample of the block can matter —
// every sample.
// swarm_distance is 1-Lipschitz in the relative position, which within a block moves at most
// `slack` from the middle (the speed bounds of both times half a block, plus any jumps). Stops
// when visit returns true; returns whether it did.
// `position(k)` is the plan's position at sample k: cached by measure(), which needs them all, and
// evaluated only where visited by closer_than().
template <class Position, class Skip, class Visit>
bool visit_pair(const traj::Trajectory& plan, Position&& position, const Samples& samples,
                const traj::Trajectory& other, double downwash, Skip&& skip, Visit&& visit) {
  constexpr int kBlock = 10;
  const double offset = other.local_time(plan.t0_ns());
  const auto distance = [&](int k) {
    return swarm_distance(position(k) - motion(other, offset + samples.t(k)).p, downwash);
  };
  const double slack = (speed_bound(plan) + speed_bound(other)) * (kBlock / 2) * samples.dt + position_jumps(plan) +
                       position_jumps(other);
  for (int first = 0; first <= samples.last; first += kBlock) {
    const int last = std::min(first + kBlock - 1, samples.last);
    const int middle = std::min(first + kBlock / 2, last);
    const double d = distance(middle);
    if (visit(middle, d)) return true;
    if (skip(d, slack)) continue;
    for (int k = first; k <= last; ++k)
      if (k != middle && visit(k, distance(k))) return true;
  }
  return false;
}

void require_plan(const traj::Trajectory& plan, double dt, double window, const char* who) {
  if (plan.empty() || plan.dim() != 3)
    throw std::invalid_argument(std::string(who) + ": expected a non-empty 3-D plan");
  if (!(dt > 0.0)) throw std::invalid_argument(std::string(who) + ": dt must be positive");
  if (!(window > 0.0)) throw std::invalid_argument(std::string(who) + ": window must be positive");
}

}  // namespace

Clearance measure(const traj::Trajectory& plan, std::int64_t from_ns, const DistanceFunction& distance,
                  const std::vector<const traj::Trajectory*>& others, double downwash, double dt, double window) {
  require_plan(plan, dt, window, "measure");
  const Samples samples(plan, from_ns, dt, window);
  std::vector<Eigen::Vector3d> p(std::size_t(samples.last) + 1);
  Clearance c;
  for (int k = 0; k <= samples.last; ++k) {
    const double t = samples.t(k);
    p[std::size_t(k)] = plan.position(t);
    c.speed = std::max(c.speed, plan.velocity(t).norm());
    c.accel = std::max(c.accel, plan.acceleration(t).norm());
    if (distance) c.obstacle = std::min(c.obstacle, distance(p[std::size_t(k)], nullptr));
  }
  // A block that cannot come below the closest distance found so far is left out: the same minimum.
  for (const traj::Trajectory* other : others)
    if (!other->empty())
      visit_pair(
          plan, [&](int k) { return p[std::size_t(k)]; }, samples, *other, downwash,
          [&](double d, double slack) { return d - slack >= c.agents; },
          [&](int, double d) {
            c.agents = std::min(c.agents, d);
            return false;
          });
  return c;
}

bool closer_than(const traj::Trajectory& plan, std::int64_t from_ns, const traj::Trajectory& other, double threshold,
                 double downwash, double dt) {
  require_plan(plan, dt, std::numeric_limits<double>::infinity(), "closer_than");
  if (other.empty()) return false;
  const Samples samples(plan, from_ns, dt);
  return visit_pair(
      plan, [&](int k) { return Eigen::Vector3d(plan.position(samples.t(k))); }, samples, other, downwash,
      [&](double d, double slack) { return d - slack >= threshold; }, [&](int, double d) { return d < threshold; });
}

double time_to_conflict(const traj::Trajectory& plan, std::int64_t from_ns,
                        const std::vector<const traj::Trajectory*>& others, double threshold, double downwash,
                        double dt, double window) {
  require_plan(plan, dt, window, "time_to_conflict");
  const Samples samples(plan, from_ns, dt, window);
  int first = samples.last + 1;
  for (const traj::Trajectory* other : others)
    if (!other->empty())
      visit_pair(
          plan, [&](int k) { return Eigen::Vector3d(plan.position(samples.t(k))); }, samples, *other, downwash,
          [&](double d, double slack) { return d - slack >= threshold; },
          [&](int k, double d) {
            if (d < threshold) first = std::min(first, k);
            return false;
          });
  return first > samples.last ? std::numeric_limits<double>::infinity() : samples.t(first) - samples.begin;
}

traj::Trajectory brake_trajectory(const State& state, double a_max, std::int64_t t0_ns) {
  if (!state.p.allFinite() || !state.v.allFinite() || !state.a.allFinite())
    throw std::invalid_argument("brake_trajectory: non-finite state");
  if (!(a_max > 0.0) || !std::isfinite(a_max)) throw std::invalid_argument("brake_trajectory: a_max must be positive");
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
  durations(durations.size() - 1) = kHoverPiece;
  coeffs.row(traj::kCoeffs * (durations.size() - 1)) = (moving ? stop : state.p).transpose();
  return traj::Trajectory(t0_ns, durations, coeffs);
}

traj::Trajectory held_at_end(const traj::Trajectory& plan) {
  if (plan.empty() || plan.dim() != 3) throw std::invalid_argument("held_at_end: expected a 3-D plan");
  const int n = plan.pieces();
  Eigen::VectorXd durations(n + 1);
  durations << plan.durations(), kHoverPiece;
  Eigen::MatrixXd coeffs = Eigen::MatrixXd::Zero(traj::kCoeffs * (n + 1), 3);
  coeffs.topRows(traj::kCoeffs * n) = plan.coeffs();
  coeffs.row(traj::kCoeffs * n) = plan.position(plan.duration()).transpose();
  return traj::Trajectory(plan.t0_ns(), durations, coeffs);
}

}  // namespace dg::planner
