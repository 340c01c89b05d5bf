#pragma once
// The per-drone trajectory optimizer [paper III-D, design.md §4.5], one step per replan (5 Hz):
//
//   min over q, T   jerk energy + rho T_Sigma + J_d (v, a limits) + J_f (slot) + J_o (ESDF) + J_s (swarm)
//
// MINCO s = 3 in 3-D, `pieces` pieces over a nominal `horizon`, from the state being flown at t0 to
// the slot's predicted position and velocity at t0 + horizon (acceleration 0), pulled in to at most
// v_max * horizon from the start and v_max in speed, so that the end is reachable when the agent is
// far behind its slot. T stays free: when the slot outruns the limits the plan stretches and J_f pulls
// it back onto the slot's timeline.
// Initial guess: the previous plan at the same absolute times where it reaches, else the slot (pulled
// in the same way); when that plan hits an obstacle, the same guess bent sideways (`detours`).
//
// After the solve the plan is measured densely over its first check_window seconds
// (planner/safety.hpp). It is returned only if it passes: obstacle distance >= r_a, downwash
// distance to every other agent >= 2 r_a at the same absolute times (or, from a start already
// closer, no closer than the start), |v|, |a| <= limit_tolerance x limits. Otherwise the previous
// plan is kept if it passes the same check from t0 on and either ends at rest or still runs
// keep_margin seconds; else the agent brakes to a hover along its current velocity. When that brake
// fails the check too, stops optimized clear of obstacles and the others (no slot, ending at rest
// near the straight stopping point) are tried, and the first that passes is flown. If none does, a
// straight brake is returned even though it fails the check (its clearance says so), as nothing
// safer is left: of those at a_max and gentler (`gentle_brakes`) that keep clear of obstacles, the
// one the others' plans meet last. Unless a fresh solve that fails the check on obstacles alone (it
// keeps clear of every other agent) falls shorter of its bounds than that brake: then that solve is
// flown (Grazing). A lost DVS (no slot) takes the same fallback path, so the agent flies its last
// plan and then brakes.
#include <cstdint>
#include <vector>

#include "planner/safety.hpp"
#include "planner/swarm_index.hpp"
#include "planner/terms.hpp"
#include "traj/lbfgs.hpp"
#include "traj/trajectory.hpp"

namespace dg::planner {

struct PlannerParams {
  // The mission's limits and radius, set by every caller from its scenario or command line (0 until
  // then, which the constructor rejects).
  double v_max{};  // m/s
  double a_max{};  // m/s^2
  double r_a{};    // agent radius, m: obstacle distance >= r_a, agent distance >= 2 r_a
  double horizon;  // nominal plan length, s
  int pieces;
  int samples_per_piece;
  double rho;              // time weight
  double formation_scale;  // m, delta of the pseudo-Huber J_f
  // Penalty weights of J_f, J_o, J_s and of J_d's velocity and acceleration parts.
  double w_formation, w_obstacle, w_swarm, w_v, w_a;
  double obstacle_margin;  // the penalties aim past the checked clearance by these, m
  double swarm_margin;
  double downwash;  // z semi-axis / horizontal semi-axis of the agent-agent ellipsoid
  double check_dt;  // s between safety-check samples
  // s of a plan the check covers from its start. A conflict further on is left to the replans to
  // come: until one of them succeeds the plan is flown, and a brake from inside the window, even
  // after a few late replans, still stops short of it.
  double check_window;
  double limit_tolerance;
  double keep_margin;  // s a moving previous plan must still run to be kept instead of braking
  // m: a plan that hits an obstacle is solved again from guesses bent this far aside, in this order
  std::vector<double> detours;
  // m: when the straight brake is unsafe, stops optimized clear of what it hits, ending this far to
  // the side of the straight stopping point, in this order
  std::vector<double> stop_offsets;
  // fractions of a_max: when no stop passes, straight brakes this gentle are tried beside the full one,
  // and the one the others' plans meet last is flown
  std::vector<double> gentle_brakes;
  traj::LbfgsParams lbfgs;
};

struct PlanInput {
  std::int64_t t0_ns = 0;  // start of the new plan, mission clock
  State start;             // state of the trajectory being flown at t0_ns
  SlotFunction slot;       // p_{i,f}; empty when the DVS stream is lost
  // The other agents' latest broadcast plans (3-D, absolute t0), indexed: every plan in it but
  // `self`'s. Past its end a plan is extrapolated at its final velocity, so the caller drops plans
  // too stale to trust. Null: no others. It outlives the replan.
  const SwarmIndex* others = nullptr;
  DistanceFunction distance;  // own local map; empty in free space
  // Further penalties of the solve, read as the agent's own terms (seconds since t0_ns): e.g. the
  // SF baseline's Laplacian formation cost (planner/laplacian.hpp). Not part of the safety check.
  std::vector<traj::PenaltyTerm> extra;
  int self = -1;  // this agent's id in `others`
};

enum class PlanStatus {
  Ok,            // the fresh solve passed the check
  KeptPrevious,  // no safe solve (or no slot): the previous plan, still safe from t0
  Braking,       // neither: brake_trajectory from the start state
  Grazing,       // nothing passed, and a solve short of the check on obstacles alone fell shorter than the stop
};
const char* to_string(PlanStatus status);

struct PlanResult {
  traj::Trajectory trajectory;  // what to fly and publish: 3-D, absolute t0
  PlanStatus status = PlanStatus::Braking;
  // Of `trajectory` from t0_ns on. Its agent distance is measured to the agents the index cannot rule
  // out within reach of the check's bound (2 r_a): above that it may read more, up to infinity.
  Clearance clearance;
  bool solved = false;  // a fresh candidate was produced (false without a slot or if the solver failed)
  Clearance candidate;  // of that candidate: why it was rejected, when it was
  traj::LbfgsStatus solver = traj::LbfgsStatus::NaN;
  int iterations = 0;
  double solve_ms = 0.0;  // wall time of the whole replan
  // Positions of the other agents' plans its solves' swarm terms computed (planner/terms.hpp): how
  // many of the others a replan could not rule out, over every sample of every solve.
  std::uint64_t swarm_evaluations = 0;
};

class AgentPlanner {
 public:
  explicit AgentPlanner(const PlannerParams& params);  // throws std::invalid_argument on bad params

  // Throws std::invalid_argument on a non-finite start state; everything else ends in one of the
  // statuses.
  PlanResult replan(const PlanInput& input);

  const PlannerParams& params() const { return params_; }
  const traj::Trajectory& last() const { return last_; }  // the last returned plan; empty before the first

 private:
  // Of the start state alone. A plan from a state already closer than the limits (another agent
  // changed its plan late) is safe when it gets no closer: otherwise no plan could ever pass again.
  Clearance start_clearance(const PlanInput& input) const;
  Clearance measured(const PlanInput& input, const traj::Trajectory& plan) const;  // from input.t0_ns on
  // The others' plans that may come within agents_reach() of plan's samples in measured(): the only
  // ones whose distance any bound of the check can see.
  std::vector<const traj::Trajectory*> in_reach(const PlanInput& input, const traj::Trajectory& plan) const;
  double agents_reach() const;
  double agents_bound(const Clearance& start) const;             // the check's least swarm distance
  double obstacle_bound(const Clearance& start) const;           // the check's least obstacle distance
  bool within_limits(const Clearance& c) const;                  // |v|, |a| within the check's tolerance
  bool clear(const Clearance& c, const Clearance& start) const;  // the check but for the agents
  // m by which c falls short of the check's obstacle or agent bound, the larger; 0 if it meets both
  double shortfall(const Clearance& c, const Clearance& start) const;
  bool safe(const Clearance& c, const Clearance& start) const;
  bool keepable(const PlanInput& input, const Clearance& start, Clearance& c) const;
  // detour: the initial guess bent this far sideways (m, signed) in the middle of the horizon;
  // warm_start: guess along the last plan where it reaches, else along the slot.
  traj::Trajectory solve(const PlanInput& input, double detour, bool warm_start, PlanResult& result) const;
  // The Braking fallback into result: its trajectory and clearance.
  void stop(const PlanInput& input, const Clearance& start, PlanResult& result) const;
  // The optimized stops of `stop_offsets`: the first that passes into result; false if none does.
  bool stop_aside(const PlanInput& input, const Clearance& start, PlanResult& result) const;

  PlannerParams params_;
  traj::Trajectory last_;
};

}  // namespace dg::planner
