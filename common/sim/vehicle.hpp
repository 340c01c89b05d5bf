#pragma once
// Simulated drone flying its latest plan (design.md §2, §4.8). Two tracking models:
//   Ideal        the state is the reference at the current time, exactly: a perfect vehicle. It
//                ignores the SecondOrder parameters (they are still checked) and the wind.
//   SecondOrder  a position/velocity loop with acceleration feed-forward, as a multirotor's
//                cascaded controller behaves to first approximation, following the reference `lag`
//                seconds late and shaken by white acceleration noise (thrust ripple, turbulence)
//                and by the gusts of DisturbanceParams.
//
// Beside its true state the vehicle has an estimate of it, as its autopilot and LiDAR odometry
// would: off by a slow drift and by white noise, and reported `delay` late (DisturbanceParams). The
// autopilot flies on the estimate, so a drifting drone truly flies off its plan by the drift; the
// white noise is the scatter of single samples, which the autopilot's filter smooths away. The
// planners get the estimate (odometry, scan registration), the metrics the truth.
//
// The reference is the latest plan that has started: a plan received before its t0 takes over at
// t0, and until then the plans received before it (or the hover point) still apply. Past a plan's
// end its end point is held, at rest, as an autopilot holds its last setpoint.
//
// Integration runs on a fixed grid of `step` in integer mission nanoseconds shared by every
// vehicle (the multiples of step), so the state at a time does not depend on how advance() calls
// chunk the flight, and long flights accumulate no rounding in time. The state between grid points
// is a fractional step from the last one, which meets the next grid point exactly.
#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "safety/filter.hpp"
#include "sim/gauss_markov.hpp"
#include "traj/trajectory.hpp"

namespace dg::sim {

struct VehicleParams {
  enum class Model { Ideal, SecondOrder };
  Model model = Model::Ideal;
  // SecondOrder: p'' = a_ref(t - lag) + omega^2 (p_ref(t - lag) - p) + 2 zeta omega (v_ref(t - lag) - v) + w.
  // Integrated with semi-implicit Euler (v += h p'', then p += h v): with noise the scheme is
  // Euler–Maruyama whatever the deterministic order, so RK4 would buy nothing; at a small
  // omega * step its error is far below the model's own; and like the continuous loop it tracks a
  // constant-velocity reference with zero steady-state error (to the lagged reference). It is stable for
  // omega step (omega step + 4 zeta) < 4, which the constructor checks.
  double omega;  // rad/s, natural frequency of the loop
  double zeta;   // damping ratio
  double lag;    // s: the reference reaches the vehicle this late (attitude loop, link)
  // w is white noise of density accel_noise per axis, in m/s^2/sqrt(Hz): each step of h seconds
  // applies a constant acceleration drawn from N(0, accel_noise^2 / h), so the velocity performs a
  // random walk gaining accel_noise^2 m^2/s^2 of variance per second whatever the step. At hover the
  // stationary position error has per-axis variance accel_noise^2 / (4 zeta omega^3).
  double accel_noise = 0.0;
  double step;             // s, the integration step
  std::uint64_t seed = 1;  // noise
};

// What pushes a vehicle and what its estimate is off by; the numbers of each level are in the
// parameter file (`disturbance:`, design.md §4.8). All zero, as by default: the vehicle is exact and
// so is its estimate.
struct WindParams {
  double sigma = 0.0;  // m/s^2: the gust acceleration's stationary standard deviation per axis
  double tau = 0.0;    // s: its correlation time (GaussMarkov); > 0 when sigma is
  // In [0, 1]: the share of the variance that is the swarm's, the same for every drone at a time.
  double shared = 0.0;
};

struct LocalisationParams {
  double position_noise = 0.0;  // m per axis, white: each odometry sample and scan registration its own
  double velocity_noise = 0.0;  // m/s per axis, white, odometry only
  double drift = 0.0;           // m per axis: the slow error's stationary standard deviation
  double drift_tau = 0.0;       // s: its correlation time (GaussMarkov); > 0 when drift is
};

struct DisturbanceParams {
  WindParams wind;
  LocalisationParams localisation;
  double delay = 0.0;            // s: odometry reports the estimate of this long ago
  std::uint64_t seed = 1;        // this drone's gusts, drift and noise
  std::uint64_t swarm_seed = 1;  // the shared gust: the same for every drone of a run
};

// Why `p` cannot be flown ("wind.shared must be in [0, 1]: ..."), or "" when it can: the parameter
// file reports it at the level's key, the Vehicle throws it.
std::string problem(const DisturbanceParams& p);

struct VehicleState {
  // a: for SecondOrder the loop's commanded acceleration without the noise w, which being white has
  // no value at an instant (a sample would scale with 1 / sqrt(step)).
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
};

class Vehicle {
 public:
  // Starts hovering at `hover` (at rest) at mission time t_ns. Throws std::invalid_argument on bad
  // params: non-finite values, hover included; omega, zeta or step <= 0; lag or accel_noise < 0;
  // step or lag not representable in nanoseconds; an unstable step for omega and zeta (see above);
  // a problem() of the disturbance.
  Vehicle(const Eigen::Vector3d& hover, std::int64_t t_ns, VehicleParams params, DisturbanceParams disturbance = {});

  // Latest plan (3-D, absolute t0_ns, see traj/trajectory.hpp). Before a plan's t0 the reference is
  // the previous plan (or the hover point); past its end its end point, at rest. Throws
  // std::invalid_argument unless the trajectory is 3-D and non-empty.
  void set_plan(traj::Trajectory plan);
  // Advances to mission time t_ns >= time_ns() (earlier: no-op). Ideal: state = reference at t_ns
  // exactly. Calling it at time_ns() again refreshes the state for a plan set since.
  void advance(std::int64_t t_ns);

  // The last line between the plan and the motors (safety::Guard): given the autopilot's own
  // estimate (the truth plus the drift) and the loop's command at a grid point, the acceleration to
  // fly over that step instead. SecondOrder only: the ideal vehicle has no loop to correct.
  // The guard is the caller's and outlives the vehicle's flight.
  void set_guard(safety::Guard* guard) { guard_ = guard; }

  // The truth: what the metrics measure.
  const VehicleState& state() const { return state_; }
  std::int64_t time_ns() const { return time_ns_; }
  // What the odometry reports now: the true state `delay` ago (interpolated between the times the
  // vehicle was advanced to; held at its start before that), plus the drift and the white noise of
  // that time. Without a disturbance, state() exactly.
  VehicleState estimate() const;
  // The error of the position a scan taken now is registered with: the drift and the position noise
  // now (the estimate's at zero delay). None without either.
  std::optional<Eigen::Vector3d> registration_error() const;

 private:
  VehicleState reference(std::int64_t t_ns) const;
  // The SecondOrder loop's acceleration without noise at true position p, velocity v, time t_ns: it
  // closes on the estimate, the truth plus the drift.
  Eigen::Vector3d command(const Eigen::Vector3d& p, const Eigen::Vector3d& v, std::int64_t t_ns) const;
  // Semi-implicit Euler from the integrator state over dt_ns, with the current noise and gust.
  VehicleState integrate(std::int64_t dt_ns) const;
  std::int64_t next_grid_ns(std::int64_t t_ns) const;
  void draw_noise();
  void guard_step();  // the guard's correction for the step from x_ns_
  // A true p, v at t_ns as the autopilot believes them: off by the localisation drift.
  void add_drift(Eigen::Vector3d& p, Eigen::Vector3d& v, std::int64_t t_ns) const;
  void drop_finished_plans();
  void remember();  // the true state now, for the delayed estimate

  VehicleParams params_;
  DisturbanceParams disturbance_;
  std::int64_t step_ns_, lag_ns_, delay_ns_;
  Eigen::Vector3d hover_;
  // Plans by increasing t0; the reference at t is the last with t0 <= t. A plan starting no later
  // than a previously received one replaces it, since it covers all of its times.
  std::vector<traj::Trajectory> plans_;

  // SecondOrder integrator: p, v at x_ns_ (the start time or a grid point) and the noise and gust
  // acceleration for the step from there to the next grid point.
  VehicleState x_;
  std::int64_t x_ns_;
  Eigen::Vector3d noise_ = Eigen::Vector3d::Zero();
  safety::Guard* guard_ = nullptr;
  Eigen::Vector3d correction_ = Eigen::Vector3d::Zero();  // the guard's, held over the step as the noise is
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  // Each absent when its sigma is zero, so that no zero is added anywhere.
  std::optional<GaussMarkov> gust_, shared_gust_, drift_;
  std::uint64_t position_noise_seed_, velocity_noise_seed_;
  // The true states over the last `delay` (and the one before), by time: delay > 0 only.
  std::deque<std::pair<std::int64_t, VehicleState>> history_;

  VehicleState state_;  // at time_ns_
  std::int64_t time_ns_;
};

}  // namespace dg::sim
