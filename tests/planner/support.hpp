#pragma once
// Shared by the planner tests: analytic obstacle fields with exact gradients, slots, and a closed
// loop that flies each agent perfectly along the plan it was last given.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "params/params.hpp"
#include "planner/agent_planner.hpp"

namespace dg::planner::test {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kMission = 1'700'000'000 * kSecond;  // a realistic mission-clock epoch

inline std::int64_t at(double seconds) { return kMission + static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

// The shipped planner parameters (deploy/params/default.yaml) for the mission the tests fly:
// r_a 0.2 m, v_max 2 m/s, a_max 7 m/s^2.
inline PlannerParams planner_params() {
  PlannerParams p = params::defaults().agent.planner;
  p.v_max = 2.0;
  p.a_max = 7.0;
  p.r_a = 0.2;
  return p;
}
inline AgentParams agent_params() {
  AgentParams p = params::defaults().agent;
  p.planner = planner_params();
  return p;
}

struct Box {
  Eigen::Vector3d centre, half;
};

// Signed distance to a union of boxes, exact (negative inside), with its gradient.
inline DistanceFunction boxes(std::vector<Box> list) {
  return [list](const Eigen::Vector3d& p, Eigen::Vector3d* gradient) {
    double best = std::numeric_limits<double>::infinity();
    for (const Box& b : list) {
      const Eigen::Vector3d d = p - b.centre, q = d.cwiseAbs() - b.half, out = q.cwiseMax(0.0);
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      double dist;
      if (out.norm() > 0.0) {
        dist = out.norm();
        g = d.cwiseSign().cwiseProduct(out) / dist;
      } else {
        Eigen::Index axis;
        dist = q.maxCoeff(&axis);
        g(axis) = d(axis) >= 0.0 ? 1.0 : -1.0;
      }
      if (dist < best) {
        best = dist;
        if (gradient) *gradient = g;
      }
    }
    return best;
  };
}

// A slot moving at constant velocity v from p0 at mission time `since` (seconds).
inline SlotFunction line_slot(const Eigen::Vector3d& p0, const Eigen::Vector3d& v, double since = 0.0) {
  return [p0, v, since](std::int64_t epoch_ns, double t) {
    const double s = 1e-9 * static_cast<double>(epoch_ns - at(since)) + t;
    return Motion{p0 + s * v, v};
  };
}

// One agent in the closed loop: it flies exactly what its planner returned.
struct Agent {
  AgentPlanner planner;
  State initial;
  SlotFunction slot;
  std::vector<std::int64_t> starts;     // replan times
  std::vector<traj::Trajectory> flown;  // plan flown from starts[k] to starts[k + 1]
  std::vector<PlanStatus> statuses;

  const traj::Trajectory* flying(std::int64_t t_ns) const {
    const auto it = std::upper_bound(starts.begin(), starts.end(), t_ns);
    return it == starts.begin() ? nullptr : &flown[it - starts.begin() - 1];
  }
  State state(std::int64_t t_ns) const {
    const traj::Trajectory* plan = flying(t_ns);
    if (!plan) return initial;
    const double t = plan->local_time(t_ns);
    return {plan->position(t), plan->velocity(t), plan->acceleration(t)};
  }
};

// Replans every agent at 5 Hz from `from` to `to` seconds, in order, each against the latest plans of
// the others.
inline void fly(std::vector<Agent>& agents, const DistanceFunction& distance, double from, double to,
                double period = 0.2) {
  for (double t = from; t < to - 1e-9; t += period) {
    const std::int64_t now = at(t);
    for (std::size_t i = 0; i < agents.size(); ++i) {
      SwarmIndex others(now);
      for (std::size_t j = 0; j < agents.size(); ++j)
        if (!agents[j].flown.empty()) others.set(static_cast<int>(j), agents[j].flown.back());
      PlanInput input{now, agents[i].state(now), agents[i].slot, &others, distance, {}, static_cast<int>(i)};
      const PlanResult r = agents[i].planner.replan(input);
      agents[i].starts.push_back(now);
      agents[i].flown.push_back(r.trajectory);
      agents[i].statuses.push_back(r.status);
    }
  }
}

// Dense samples of the flown motion from `from` to `to` seconds.
template <class F>
void for_each_instant(double from, double to, F&& f, double dt = 0.005) {
  for (double t = from; t <= to + 1e-12; t += dt) f(at(t));
}

}  // namespace dg::planner::test
