#pragma once
// The in-process runner behind `dg-run SCENARIO --inproc` (design.md §2, §5, §7): the simulator,
// mapper, PAAS, guidance and every agent of the services, composed in one process on a lockstep
// simulated clock, so a mission is deterministic (same scenario, options and seed: same metrics,
// bit for bit, apart from the measured wall times) and runs as fast as the machine allows.
//
// It runs the same library code as the services with the same rates (LiDAR 10 Hz, agents and
// guidance 5 Hz, swarm map 2 Hz) and hands every output to its consumers at once; transport delay
// is what the multi-process emulation (dg-launch) is for. Guidance and agents plan half a period
// apart, so an agent never follows a DVS older than 0.1 s. The metrics are sampled every 10 ms
// along the flown states, the design.md §7 rate.
//
// The mission ends at the time limit, or earlier once every event has been applied and recovered
// and the swarm is formed at the goal.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "guidance/guidance.hpp"
#include "metrics/metrics.hpp"
#include "params/params.hpp"
#include "planner/agent_host.hpp"
#include "scenario/scenario.hpp"
#include "sim/disturbance.hpp"
#include "sim/lidar.hpp"
#include "sim/vehicle.hpp"

namespace dg::runner {

struct Progress {
  double t = 0.0, time_limit = 0.0;  // mission seconds
  int agents = 0;
  double e_dist = 0.0;
  double wall_seconds = 0.0;
};

// What keeps the swarm in formation. Laplacian is the SF baseline of the gap benchmark (Quan et
// al., ICRA 2022): no DVS; at the guidance rate a global path of the formation's centre is kept on
// the swarm map (planner::GlobalPath), and every agent plans with Agent::plan_to_goal toward its
// target on it.
enum class FormationMethod { Dvs, Laplacian };

struct RunOptions {
  std::optional<std::uint64_t> seed;  // LiDAR noise and the disturbance; default: the scenario's seed
  // What the run flies; default: the scenario's (its params: section on the shipped defaults).
  // The rates must give whole 10 ms ticks.
  std::optional<params::Params> params;
  // What the drones fly (sim/disturbance.hpp): the planners get each vehicle's estimate (odometry,
  // scan registration), the metrics its truth. Default: the scenario's level.
  std::optional<sim::Level> disturbance;
  // Over the level's tracking (--vehicle, --accel-noise): ideal, or second-order on the parameters'
  // `vehicle:` loop; the white acceleration noise density, m/s^2/sqrt(Hz).
  std::optional<sim::VehicleParams::Model> vehicle;
  std::optional<double> accel_noise;
  // The last-line filter between each plan and its vehicle (safety::Guard; second-order vehicles).
  bool safety_filter = true;
  FormationMethod formation = FormationMethod::Dvs;
  guidance::Deformation deform;  // Dvs only: all on; off: the gap benchmark's baselines
  std::string out_dir;           // non-empty: keep the run there (runner/recording.hpp)
  // Stress: each cycle, each drone misses its replan with this probability (its own seeded stream),
  // as a drone whose dg-agent host fell behind: it flies on its last plan and answers no conflict
  // that cycle. In [0, 1), else run_mission throws std::invalid_argument.
  double late_replans = 0.0;
  // Drones sense and plan side by side on this many threads (<= 0: one per core). The metrics do
  // not depend on it.
  int threads = 0;
  std::function<void(const Progress&)> progress;  // once per simulated second
  // Every agent replan's outcome as it is flown, on the thread that planned it, one at a time
  // (dg-bench scale counts the swarm term's work per replan).
  std::function<void(const planner::PlanResult&)> replanned;
};

// Throws std::runtime_error when the run folder cannot be written; a scenario is valid by
// construction (scenario::load_scenario).
metrics::Summary run_mission(const scenario::Scenario& scenario, const RunOptions& options = {});

}  // namespace dg::runner
