#include "sim/vehicle.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace dg::sim {
namespace {

const VehicleParams& checked(const VehicleParams& p) {
  if (!std::isfinite(p.omega) || !std::isfinite(p.zeta) || !std::isfinite(p.lag) || !std::isfinite(p.accel_noise) ||
      !std::isfinite(p.step))
    throw std::invalid_argument("vehicle: non-finite parameter");
  if (p.omega <= 0.0 || p.zeta <= 0.0 || p.step <= 0.0)
    throw std::invalid_argument("vehicle: omega, zeta and step must be > 0");
  if (p.lag < 0.0 || p.accel_noise < 0.0) throw std::invalid_argument("vehicle: lag and accel_noise must be >= 0");
  // Both become integer nanoseconds and are added to mission times (~1e18 ns).
  if (p.step < 1e-9 || p.step > 1e9 || p.lag > 1e9)
    throw std::invalid_argument("vehicle: step must be >= 1 ns, and step and lag <= 1e9 s");
  const double x = p.omega * p.step;
  if (x * (x + 4.0 * p.zeta) >= 4.0)
    throw std::invalid_argument("vehicle: step too large for omega and zeta, the integration would diverge");
  return p;
}

std::int64_t to_ns(double seconds) { return std::llround(seconds * 1e9); }

}  // namespace

Vehicle::Vehicle(const Eigen::Vector3d& hover, std::int64_t t_ns, VehicleParams params)
    : params_(checked(params)),
      step_ns_(to_ns(params_.step)),
      lag_ns_(to_ns(params_.lag)),
      hover_(hover),
      x_ns_(t_ns),
      rng_(params_.seed),
      time_ns_(t_ns) {
  if (!hover.allFinite()) throw std::invalid_argument("vehicle: the hover point must be finite");
  x_.p = hover;
  state_ = x_;
  draw_noise();
}

void Vehicle::set_plan(traj::Trajectory plan) {
  if (plan.empty() || plan.dim() != 3)
    throw std::invalid_argument("vehicle: the plan must be a non-empty 3-D trajectory");
  while (!plans_.empty() && plans_.back().t0_ns() >= plan.t0_ns()) plans_.pop_back();
  plans_.push_back(std::move(plan));
  drop_finished_plans();
}

void Vehicle::advance(std::int64_t t_ns) {
  if (t_ns < time_ns_) return;
  time_ns_ = t_ns;
  if (params_.model == VehicleParams::Model::Ideal) {
    state_ = reference(t_ns);
  } else {
    for (std::int64_t next = next_grid_ns(x_ns_); next <= t_ns; next = next_grid_ns(x_ns_)) {
      x_ = integrate(next - x_ns_);
      x_ns_ = next;
      draw_noise();
    }
    state_ = integrate(t_ns - x_ns_);
    state_.a = command(state_.p, state_.v, t_ns);
  }
  drop_finished_plans();
}

VehicleState Vehicle::reference(std::int64_t t_ns) const {
  for (auto plan = plans_.rbegin(); plan != plans_.rend(); ++plan) {
    if (plan->t0_ns() > t_ns) continue;
    const double t = plan->local_time(t_ns);
    return {plan->position(t), plan->velocity(t), plan->acceleration(t)};
  }
  return {hover_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

Eigen::Vector3d Vehicle::command(const Eigen::Vector3d& p, const Eigen::Vector3d& v, std::int64_t t_ns) const {
  const VehicleState r = reference(t_ns - lag_ns_);
  const double w = params_.omega;
  return r.a + w * w * (r.p - p) + 2.0 * params_.zeta * w * (r.v - v);
}

VehicleState Vehicle::integrate(std::int64_t dt_ns) const {
  const double h = 1e-9 * static_cast<double>(dt_ns);
  VehicleState y;
  y.v = x_.v + h * (command(x_.p, x_.v, x_ns_) + noise_);
  y.p = x_.p + h * y.v;
  return y;
}

std::int64_t Vehicle::next_grid_ns(std::int64_t t_ns) const {
  const std::int64_t r = t_ns % step_ns_;  // negative for negative t_ns: round toward zero
  return t_ns - r + (r < 0 ? 0 : step_ns_);
}

void Vehicle::draw_noise() {
  if (params_.accel_noise == 0.0) return;
  // Density convention (see VehicleParams): the step's length h sets the sample's spread.
  const double h = 1e-9 * static_cast<double>(next_grid_ns(x_ns_) - x_ns_);
  const double sigma = params_.accel_noise / std::sqrt(h);
  for (int i = 0; i < 3; ++i) noise_(i) = sigma * normal_(rng_);
}

void Vehicle::drop_finished_plans() {
  // The earliest time the reference is still asked for: now, or the next step's start when lagged.
  const std::int64_t earliest = params_.model == VehicleParams::Model::Ideal ? time_ns_ : x_ns_ - lag_ns_;
  std::size_t first = 0;  // the last plan started by `earliest`; those before it never apply again
  while (first + 1 < plans_.size() && plans_[first + 1].t0_ns() <= earliest) ++first;
  plans_.erase(plans_.begin(), plans_.begin() + static_cast<std::ptrdiff_t>(first));
}

}  // namespace dg::sim
