#include "planner/agent_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "traj/objective.hpp"
#include "util/clock.hpp"

namespace dg::planner {
namespace {

constexpr double kRounding = 1e-6;  // m: a plan's first sample is its start state up to rounding

// The horizontal unit vector to the left of direction d; +y when d is vertical or zero.
Eigen::Vector3d horizontal_side(const Eigen::Vector3d& d) {
  const Eigen::Vector3d left(-d.y(), d.x(), 0.0);
  return left.norm() > 1e-6 ? Eigen::Vector3d(left.normalized()) : Eigen::Vector3d::UnitY();
}

}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::KeptPrevious:
      return "kept previous";
    case PlanStatus::Braking:
      return "braking";
    case PlanStatus::Grazing:
      return "grazing";
  }
  return "unknown";
}

AgentPlanner::AgentPlanner(const PlannerParams& params) : params_(params) {
  const PlannerParams& p = params_;
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("PlannerParams: ") + what);
  };
  auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  require(positive(p.v_max) && positive(p.a_max) && positive(p.r_a), "v_max, a_max and r_a must be positive");
  require(positive(p.horizon) && p.pieces >= 1 && p.samples_per_piece >= 1,
          "horizon, pieces and samples must be positive");
  require(p.rho >= 0.0 && std::isfinite(p.rho), "rho must be >= 0");
  require(positive(p.formation_scale), "formation_scale must be positive");
  require(
      positive(p.w_formation) && positive(p.w_obstacle) && positive(p.w_swarm) && positive(p.w_v) && positive(p.w_a),
      "weights must be positive");
  require(p.obstacle_margin >= 0.0 && p.swarm_margin >= 0.0, "margins must be >= 0");
  require(p.downwash >= 1.0 && std::isfinite(p.downwash), "downwash must be >= 1");
  require(std::all_of(p.stop_offsets.begin(), p.stop_offsets.end(), [](double o) { return std::isfinite(o); }),
          "stop_offsets must be finite");
  require(std::all_of(p.gentle_brakes.begin(), p.gentle_brakes.end(), [](double f) { return f > 0.0 && f < 1.0; }),
          "gentle_brakes must be in (0, 1)");
  require(positive(p.check_dt) && p.limit_tolerance >= 1.0 && p.keep_margin >= 0.0 && p.check_window > 0.0,
          "check_dt > 0, limit_tolerance >= 1, keep_margin >= 0, check_window > 0");
}

Clearance AgentPlanner::start_clearance(const PlanInput& input) const {
  Clearance c;
  if (input.distance) c.obstacle = input.distance(input.start.p, nullptr);
  if (!input.others) return c;
  std::vector<int> near;
  input.others->near(input.start.p.head<2>(), agents_reach(), input.t0_ns, input.self, near);
  for (const int id : near) {
    const traj::Trajectory& other = input.others->plan(id);
    c.agents = std::min(
        c.agents, swarm_distance(input.start.p - motion(other, other.local_time(input.t0_ns)).p, params_.downwash));
  }
  return c;
}

double AgentPlanner::agents_reach() const {
  // The check compares agent distances with at most 2 r_a, and the start's with 2 r_a + kRounding
  // (agents_bound): an agent further than that from every sample changes no answer.
  return 2.0 * params_.r_a + kRounding;
}

std::vector<const traj::Trajectory*> AgentPlanner::in_reach(const PlanInput& input,
                                                            const traj::Trajectory& plan) const {
  std::vector<const traj::Trajectory*> out;
  if (!input.others) return out;
  // measure()'s sample span: from the plan's state at t0 (its end, once it is over) for check_window.
  const double begin = std::clamp(plan.local_time(input.t0_ns), 0.0, plan.duration());
  const double end = std::min(plan.duration(), begin + params_.check_window);
  std::vector<int> near;
  input.others->near(plan, agents_reach(), plan.t0_ns() + util::to_ns(begin), plan.t0_ns() + util::to_ns(end),
                     input.self, near);
  for (const int id : near) out.push_back(&input.others->plan(id));
  return out;
}

Clearance AgentPlanner::measured(const PlanInput& input, const traj::Trajectory& plan) const {
  return measure(plan, input.t0_ns, input.distance, in_reach(input, plan), params_.downwash, params_.check_dt,
                 params_.check_window);
}

double AgentPlanner::agents_bound(const Clearance& start) const {
  return std::min(2.0 * params_.r_a, start.agents - kRounding);
}

double AgentPlanner::obstacle_bound(const Clearance& start) const {
  return std::min(params_.r_a, start.obstacle - kRounding);
}

bool AgentPlanner::within_limits(const Clearance& c) const {
  const PlannerParams& p = params_;
  return c.speed <= p.limit_tolerance * p.v_max && c.accel <= p.limit_tolerance * p.a_max;
}

bool AgentPlanner::clear(const Clearance& c, const Clearance& start) const {
  return c.obstacle >= obstacle_bound(start) && within_limits(c);
}

double AgentPlanner::shortfall(const Clearance& c, const Clearance& start) const {
  return std::max({0.0, obstacle_bound(start) - c.obstacle, agents_bound(start) - c.agents});
}

bool AgentPlanner::safe(const Clearance& c, const Clearance& start) const {
  return clear(c, start) && c.agents >= agents_bound(start);
}

bool AgentPlanner::keepable(const PlanInput& input, const Clearance& start, Clearance& c) const {
  if (last_.empty()) return false;
  c = measured(input, last_);
  const double end = last_.duration();
  const bool at_rest = last_.velocity(end).norm() < 1e-6 && last_.acceleration(end).norm() < 1e-6;
  return safe(c, start) && (at_rest || end - last_.local_time(input.t0_ns) >= params_.keep_margin);
}

traj::Trajectory AgentPlanner::solve(const PlanInput& input, double detour, bool warm_start, PlanResult& result) const {
  const PlannerParams& p = params_;
  const int M = p.pieces;
  const double step = p.horizon / M;
  // The slot at t seconds, pulled in to where the agent can be by then: v_max t from the start.
  auto reachable = [&](double t) {
    Motion m = input.slot(input.t0_ns, t);
    const Eigen::Vector3d ahead = m.p - input.start.p;
    m.p = input.start.p + ahead * std::min(1.0, p.v_max * t / std::max(ahead.norm(), 1e-12));
    m.v *= std::min(1.0, p.v_max / std::max(m.v.norm(), 1e-12));
    return m;
  };
  const Motion end = reachable(p.horizon);
  if (!end.p.allFinite() || !end.v.allFinite()) return {};
  Eigen::MatrixXd head(3, 3), tail(3, 3);
  head << input.start.p, input.start.v, input.start.a;
  tail << end.p, end.v, Eigen::Vector3d::Zero();

  Eigen::MatrixXd q(3, M - 1);
  const double warm = last_.empty() ? 0.0 : last_.local_time(input.t0_ns);
  const Eigen::Vector3d side = horizontal_side(end.p - input.start.p);
  for (int k = 1; k < M; ++k) {
    const double t = k * step;
    const bool reaches = warm_start && !last_.empty() && warm + t <= last_.duration();
    q.col(k - 1) =
        (reaches ? Eigen::Vector3d(last_.position(warm + t)) : reachable(t).p) + detour * std::sin(M_PI * k / M) * side;
  }

  traj::SampledPenalty penalty(p.samples_per_piece,
                               {traj::dynamic_limits(p.v_max, p.a_max, p.w_v, p.w_a),
                                formation_term(input.slot, input.t0_ns, p.w_formation, p.formation_scale)});
  if (input.distance) penalty.add(obstacle_term(input.distance, p.r_a + p.obstacle_margin, p.w_obstacle));
  // Only with another plan to keep from: a term that adds nothing still adds 0.0, and a sign of zero.
  if (input.others && input.others->plans().size() > input.others->plans().count(input.self))
    penalty.add(swarm_term(*input.others, input.self, input.t0_ns, 2.0 * p.r_a + p.swarm_margin, p.downwash, p.w_swarm,
                           &result.swarm_evaluations));
  for (const traj::PenaltyTerm& term : input.extra) penalty.add(term);
  traj::MincoObjectiveN<3> objective(head, tail, M, p.rho, std::move(penalty));
  Eigen::VectorXd x = objective.pack(q, Eigen::VectorXd::Constant(M, step));
  const traj::LbfgsResult r = traj::minimize(std::ref(objective), x, p.lbfgs);
  result.solver = r.status;
  result.iterations = r.iterations;
  if (r.status == traj::LbfgsStatus::NaN || !std::isfinite(r.cost)) return {};
  try {
    return objective.trajectory(x, input.t0_ns);
  } catch (const std::runtime_error&) {  // durations driven numerically singular
    return {};
  }
}

void AgentPlanner::stop(const PlanInput& input, const Clearance& start, PlanResult& result) const {
  const PlannerParams& p = params_;
  result.trajectory = brake_trajectory(input.start, p.a_max, input.t0_ns);
  result.clearance = measured(input, result.trajectory);
  if (safe(result.clearance, start) || stop_aside(input, start, result)) return;
  // Nothing stops clear of the others' plans: typically a neighbour close behind, whose plan runs
  // through every stopping point ahead. It will brake too once it hears of this one, a replan or two
  // late; braking gentler gives it that time, and braking straight on steers into no one.
  const auto conflict = [&](const traj::Trajectory& brake) {
    return time_to_conflict(brake, input.t0_ns, in_reach(input, brake), agents_bound(start), p.downwash, p.check_dt,
                            p.check_window);
  };
  double latest = conflict(result.trajectory);
  for (double fraction : p.gentle_brakes) {
    traj::Trajectory brake = brake_trajectory(input.start, fraction * p.a_max, input.t0_ns);
    const Clearance c = measured(input, brake);
    if (!clear(c, start)) continue;
    if (const double t = conflict(brake); t > latest) {
      latest = t;
      result.trajectory = std::move(brake);
      result.clearance = c;
    }
  }
}

bool AgentPlanner::stop_aside(const PlanInput& input, const Clearance& start, PlanResult& result) const {
  const PlannerParams& p = params_;
  // The straight brake runs into something, typically a neighbour flying its plan through where this
  // drone stops. Stop optimized clear of it instead, at half the braking deceleration, straight on and
  // to either side. An optimized stop that fails the check too is not flown: neighbours braking at
  // the same time each took the one that overlapped least, and steered into each other.
  const Eigen::Vector3d& v = input.start.v;
  const Eigen::Vector3d side = horizontal_side(v);
  const Eigen::Vector3d straight = input.start.p + v * v.norm() / p.a_max;
  PlanInput to_stop = input;
  to_stop.extra.clear();  // a baseline's formation cost has no say in how to stop
  for (double offset : p.stop_offsets) {
    const Eigen::Vector3d point = straight + offset * side;
    to_stop.slot = [point](std::int64_t, double) { return Motion{point, Eigen::Vector3d::Zero()}; };
    PlanResult scratch;
    traj::Trajectory plan = solve(to_stop, 0.0, false, scratch);
    result.swarm_evaluations += scratch.swarm_evaluations;
    if (plan.empty()) continue;
    if (const Clearance c = measured(input, plan); safe(c, start)) {
      result.trajectory = std::move(plan);
      result.clearance = c;
      return true;
    }
  }
  return false;
}

PlanResult AgentPlanner::replan(const PlanInput& input) {
  const auto started = std::chrono::steady_clock::now();
  if (!input.start.p.allFinite() || !input.start.v.allFinite() || !input.start.a.allFinite())
    throw std::invalid_argument("AgentPlanner::replan: non-finite start state");

  PlanResult result;
  const Clearance start = start_clearance(input);
  // A plan straight through an obstacle is a local minimum the penalties may not leave (an obstacle
  // dead ahead pushes back, not aside): then start again from guesses bent to either side.
  std::vector<double> detours{0.0};
  detours.insert(detours.end(), params_.detours.begin(), params_.detours.end());
  PlanResult graze;  // of the solves that fail on obstacles alone, the one that comes least close
  for (double detour : detours) {
    if (!input.slot) break;
    traj::Trajectory candidate = solve(input, detour, true, result);
    result.solved = result.solved || !candidate.empty();
    if (candidate.empty()) continue;
    const Clearance c = measured(input, candidate);
    if (detour == 0.0) result.candidate = c;
    if (safe(c, start)) {
      result.status = PlanStatus::Ok;
      result.clearance = c;
      result.trajectory = std::move(candidate);
      break;
    }
    const bool grazes = within_limits(c) && c.agents >= agents_bound(start);
    if (grazes && (graze.trajectory.empty() || c.obstacle > graze.clearance.obstacle)) {
      graze.clearance = c;
      graze.trajectory = std::move(candidate);  // not needed past this point of the loop
    }
    if (c.obstacle >= std::min(params_.r_a, start.obstacle)) break;  // not an obstacle problem: no detour helps
  }
  if (result.trajectory.empty()) {
    if (keepable(input, start, result.clearance)) {
      result.status = PlanStatus::KeptPrevious;
      result.trajectory = last_;
    } else {
      result.status = PlanStatus::Braking;
      stop(input, start, result);
    }
  }
  // Nothing passed and the stop runs into someone or deeper into something: a solve that keeps clear
  // of every other agent and only grazes the obstacle margin of the map (which reads short of the
  // truth) is the smaller risk. Braking instead in front of a neighbour a replan late rear-ended it.
  if (result.status == PlanStatus::Braking && !graze.trajectory.empty() &&
      shortfall(graze.clearance, start) < shortfall(result.clearance, start)) {
    result.status = PlanStatus::Grazing;
    result.clearance = graze.clearance;
    result.trajectory = std::move(graze.trajectory);
  }
  last_ = result.trajectory;
  result.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace dg::planner
