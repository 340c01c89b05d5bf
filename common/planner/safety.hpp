#pragma once
// The check every plan passes before it is flown [design.md §4.6: "a failed solve never sends a worse
// trajectory"], and the last resort when nothing passes.
#include <cstdint>
#include <limits>
#include <vector>

#include "planner/terms.hpp"
#include "traj/trajectory.hpp"

namespace dg::planner {

// Worst values along a plan, sampled densely.
struct Clearance {
  double obstacle = std::numeric_limits<double>::infinity();  // min signed obstacle distance, m
  double agents = std::numeric_limits<double>::infinity();    // min swarm_distance to another agent at the same time, m
  double speed = 0.0;                                         // max |v|, m/s
  double accel = 0.0;                                         // max |a|, m/s^2
};

// Samples plan every dt seconds from max(from_ns, t0) for `window` seconds or to its end, and at the
// last of these; a plan that has already ended is measured at its final, held state. distance may be
// empty (free space); others are not null, and empty trajectories among them are ignored (the
// planner passes those a planner::SwarmIndex cannot rule out). Throws std::invalid_argument on an
// empty or non-3-D plan, dt <= 0 or window <= 0.
Clearance measure(const traj::Trajectory& plan, std::int64_t from_ns, const DistanceFunction& distance,
                  const std::vector<const traj::Trajectory*>& others, double downwash, double dt,
                  double window = std::numeric_limits<double>::infinity());

// Whether, at the samples of measure(), plan comes closer than `threshold` (swarm_distance) to
// other — the same answer as measure(…).agents < threshold, found with a tenth of the evaluations
// where the two stay apart (see safety.cpp). False if other is empty.
bool closer_than(const traj::Trajectory& plan, std::int64_t from_ns, const traj::Trajectory& other, double threshold,
                 double downwash, double dt);

// Seconds from the first sample of measure(…, window) to the first at which plan comes closer than
// `threshold` (swarm_distance) to any of others; infinity if none does. Throws as measure().
double time_to_conflict(const traj::Trajectory& plan, std::int64_t from_ns,
                        const std::vector<const traj::Trajectory*>& others, double threshold, double downwash,
                        double dt, double window = std::numeric_limits<double>::infinity());

// Constant deceleration a_max along the current velocity down to hover, then a 1 s hover piece so
// that evaluating past the end holds v = a = 0. The start acceleration is not matched: braking is
// the fallback when no smooth plan is safe. Throws std::invalid_argument on a non-finite state or
// a_max <= 0.
traj::Trajectory brake_trajectory(const State& state, double a_max, std::int64_t t0_ns);

// `plan`, then a 1 s hover piece at its end point, so that evaluating past the end holds still
// there: what the vehicle of a drone whose planner fell silent flies (its autopilot holds the last
// setpoint, sim::Vehicle as well). Without it the others would take the drone as flying on at its
// final velocity. Throws std::invalid_argument on an empty or non-3-D plan.
traj::Trajectory held_at_end(const traj::Trajectory& plan);

}  // namespace dg::planner
