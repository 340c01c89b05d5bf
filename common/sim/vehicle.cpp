#include "sim/vehicle.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "util/seed.hpp"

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

const DisturbanceParams& checked(const DisturbanceParams& p) {
  if (const std::string why = problem(p); !why.empty()) throw std::invalid_argument("vehicle: " + why);
  return p;
}

std::int64_t to_ns(double seconds) { return std::llround(seconds * 1e9); }

// The k-th stream of a drone's disturbance seed: its gust, drift and each noise apart.
std::uint64_t substream(std::uint64_t seed, std::uint64_t k) {
  return util::splitmix64(seed + 0x9E3779B97F4A7C15ull * k);
}

}  // namespace

std::string problem(const DisturbanceParams& p) {
  const WindParams& w = p.wind;
  const LocalisationParams& l = p.localisation;
  const std::pair<const char*, double> values[] = {{"wind.sigma", w.sigma},
                                                   {"wind.tau", w.tau},
                                                   {"wind.shared", w.shared},
                                                   {"localisation.position_noise", l.position_noise},
                                                   {"localisation.velocity_noise", l.velocity_noise},
                                                   {"localisation.drift", l.drift},
                                                   {"localisation.drift_tau", l.drift_tau},
                                                   {"delay", p.delay}};
  for (const auto& [key, x] : values)
    if (!std::isfinite(x) || x < 0.0) return std::string(key) + " must be finite and >= 0";
  if (w.shared > 1.0) return "wind.shared must be in [0, 1]: it is a share of the variance";
  // GaussMarkov's grid: tau / 50 in whole nanoseconds.
  if (w.sigma > 0.0 && !(w.tau >= 5e-8 && w.tau <= 1e9))
    return "wind.tau must be within [5e-8, 1e9] s when wind.sigma is > 0";
  if (l.drift > 0.0 && !(l.drift_tau >= 5e-8 && l.drift_tau <= 1e9))
    return "localisation.drift_tau must be within [5e-8, 1e9] s when localisation.drift is > 0";
  if (p.delay > 1e9) return "delay must be <= 1e9 s";  // added to mission times in nanoseconds
  return "";
}

Vehicle::Vehicle(const Eigen::Vector3d& hover, std::int64_t t_ns, VehicleParams params, DisturbanceParams disturbance)
    : params_(checked(params)),
      disturbance_(checked(disturbance)),
      step_ns_(to_ns(params_.step)),
      lag_ns_(to_ns(params_.lag)),
      delay_ns_(to_ns(disturbance_.delay)),
      hover_(hover),
      x_ns_(t_ns),
      rng_(params_.seed),
      position_noise_seed_(substream(disturbance_.seed, 3)),
      velocity_noise_seed_(substream(disturbance_.seed, 4)),
      time_ns_(t_ns) {
  if (!hover.allFinite()) throw std::invalid_argument("vehicle: the hover point must be finite");
  const WindParams& w = disturbance_.wind;
  if (w.sigma > 0.0 && w.shared < 1.0)
    gust_.emplace(w.sigma * std::sqrt(1.0 - w.shared), w.tau, substream(disturbance_.seed, 1));
  if (w.sigma > 0.0 && w.shared > 0.0)
    shared_gust_.emplace(w.sigma * std::sqrt(w.shared), w.tau, disturbance_.swarm_seed);
  const LocalisationParams& l = disturbance_.localisation;
  if (l.drift > 0.0) drift_.emplace(l.drift, l.drift_tau, substream(disturbance_.seed, 2));
  // Where its estimate says `hover`, so that the loop starts settled.
  x_.p = hover;
  if (drift_) x_.p -= drift_->value(t_ns);
  state_ = x_;
  draw_noise();
  remember();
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
    if (drift_) {
      state_.p -= drift_->value(t_ns);
      state_.v -= drift_->rate(t_ns);
    }
  } else {
    for (std::int64_t next = next_grid_ns(x_ns_); next <= t_ns; next = next_grid_ns(x_ns_)) {
      x_ = integrate(next - x_ns_);
      x_ns_ = next;
      draw_noise();
      guard_step();
    }
    state_ = integrate(t_ns - x_ns_);
    state_.a = command(state_.p, state_.v, t_ns) + correction_;
  }
  drop_finished_plans();
  remember();
}

VehicleState Vehicle::estimate() const {
  const std::int64_t t = time_ns_ - delay_ns_;  // when it was measured
  VehicleState e = state_;
  if (delay_ns_ > 0) {
    auto after = history_.begin();
    while (after != history_.end() && after->first <= t) ++after;
    if (after == history_.begin()) {
      e = after->second;
    } else {
      // history_ ends at time_ns_ > t: there is a record after t.
      const auto& [t0, s0] = *std::prev(after);
      const auto& [t1, s1] = *after;
      const double f = static_cast<double>(t - t0) / static_cast<double>(t1 - t0);
      e = {s0.p + f * (s1.p - s0.p), s0.v + f * (s1.v - s0.v), s0.a + f * (s1.a - s0.a)};
    }
  }
  const LocalisationParams& l = disturbance_.localisation;
  add_drift(e.p, e.v, t);
  if (l.position_noise > 0.0) e.p += l.position_noise * counter_normals(position_noise_seed_, std::uint64_t(t));
  if (l.velocity_noise > 0.0) e.v += l.velocity_noise * counter_normals(velocity_noise_seed_, std::uint64_t(t));
  return e;
}

std::optional<Eigen::Vector3d> Vehicle::registration_error() const {
  const LocalisationParams& l = disturbance_.localisation;
  if (!drift_ && l.position_noise == 0.0) return std::nullopt;
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  if (drift_) e += drift_->value(time_ns_);
  if (l.position_noise > 0.0) e += l.position_noise * counter_normals(position_noise_seed_, std::uint64_t(time_ns_));
  return e;
}

void Vehicle::remember() {
  if (delay_ns_ == 0) return;
  if (!history_.empty() && history_.back().first == time_ns_)
    history_.back().second = state_;
  else
    history_.emplace_back(time_ns_, state_);
  // Keep the last record at or before time - delay: the estimate interpolates from it.
  while (history_.size() >= 2 && history_[1].first <= time_ns_ - delay_ns_) history_.pop_front();
}

VehicleState Vehicle::reference(std::int64_t t_ns) const {
  for (auto plan = plans_.rbegin(); plan != plans_.rend(); ++plan) {
    if (plan->t0_ns() > t_ns) continue;
    const double t = plan->local_time(t_ns);
    // Past its end an autopilot holds the last setpoint, at rest.
    if (t > plan->duration())
      return {plan->position(plan->duration()), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    return {plan->position(t), plan->velocity(t), plan->acceleration(t)};
  }
  return {hover_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

Eigen::Vector3d Vehicle::command(const Eigen::Vector3d& p, const Eigen::Vector3d& v, std::int64_t t_ns) const {
  const VehicleState r = reference(t_ns - lag_ns_);
  Eigen::Vector3d p_est = p, v_est = v;
  add_drift(p_est, v_est, t_ns);
  const double w = params_.omega;
  return r.a + w * w * (r.p - p_est) + 2.0 * params_.zeta * w * (r.v - v_est);
}

VehicleState Vehicle::integrate(std::int64_t dt_ns) const {
  const double h = 1e-9 * static_cast<double>(dt_ns);
  VehicleState y;
  y.v = x_.v + h * (command(x_.p, x_.v, x_ns_) + correction_ + noise_);
  y.p = x_.p + h * y.v;
  return y;
}

std::int64_t Vehicle::next_grid_ns(std::int64_t t_ns) const {
  const std::int64_t r = t_ns % step_ns_;  // negative for negative t_ns: round toward zero
  return t_ns - r + (r < 0 ? 0 : step_ns_);
}

void Vehicle::draw_noise() {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  if (params_.accel_noise > 0.0) {
    // Density convention (see VehicleParams): the step's length h sets the sample's spread.
    const double h = 1e-9 * static_cast<double>(next_grid_ns(x_ns_) - x_ns_);
    const double sigma = params_.accel_noise / std::sqrt(h);
    for (int i = 0; i < 3; ++i) w(i) = sigma * normal_(rng_);
  }
  // The gust at the step's start, held over the step as the white noise is.
  if (gust_) w += gust_->value(x_ns_);
  if (shared_gust_) w += shared_gust_->value(x_ns_);
  noise_ = w;
}

void Vehicle::add_drift(Eigen::Vector3d& p, Eigen::Vector3d& v, std::int64_t t_ns) const {
  if (!drift_) return;
  p += drift_->value(t_ns);
  v += drift_->rate(t_ns);
}

void Vehicle::guard_step() {
  if (!guard_) return;
  VehicleState own = x_;
  add_drift(own.p, own.v, x_ns_);
  const Eigen::Vector3d commanded = command(x_.p, x_.v, x_ns_);
  correction_ = (*guard_)({own.p, own.v}, commanded, x_ns_) - commanded;
}

void Vehicle::drop_finished_plans() {
  // The earliest time the reference is still asked for: now, or the next step's start when lagged.
  const std::int64_t earliest = params_.model == VehicleParams::Model::Ideal ? time_ns_ : x_ns_ - lag_ns_;
  std::size_t first = 0;  // the last plan started by `earliest`; those before it never apply again
  while (first + 1 < plans_.size() && plans_[first + 1].t0_ns() <= earliest) ++first;
  plans_.erase(plans_.begin(), plans_.begin() + static_cast<std::ptrdiff_t>(first));
}

}  // namespace dg::sim
