#include "guidance/guidance.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "traj/minco.hpp"
#include "util/close_pairs.hpp"

namespace dg::guidance {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double slot_clearance(const formation::Formation& formation, const Dvs& dvs, const Environment& env) {
  const Eigen::Matrix3Xd slots = slot_positions(formation, dvs);
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < slots.cols(); ++i) d = std::min(d, env.distance(slots.col(i)));
  return d;
}

DvsHead rest_at(const Dvs& dvs) {
  DvsHead s = DvsHead::Zero();
  s.col(0) = dvs.to_vector();
  return s;
}

}  // namespace

PlanCheck check_plan(const traj::Trajectory& dvs, const formation::Formation& formation, const Environment* env,
                     double dt, double span) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  PlanCheck c{inf, inf, 0.0, 0.0, inf, inf};
  const double end = std::min(span, dvs.duration());
  const int steps = std::max(1, static_cast<int>(std::ceil(end / dt)));
  const std::vector<Eigen::Vector2d> corners = hull_corners(formation);
  for (int k = 0; k <= steps; ++k) {
    const double t = end * k / steps;
    const Dvs sigma = Dvs::from_vector(dvs.position(t)), vel = Dvs::from_vector(dvs.velocity(t)),
              acc = Dvs::from_vector(dvs.acceleration(t));
    c.min_r = std::min(c.min_r, sigma.r);
    c.min_alpha = std::min(c.min_alpha, sigma.alpha);
    if (!(sigma.r > 0.0) || !(sigma.alpha > 0.0)) continue;  // no slots to speak of
    const Eigen::Matrix3Xd slots = slot_positions(formation, sigma);
    if (env)
      for (Eigen::Index i = 0; i < slots.cols(); ++i)
        c.min_clearance = std::min(c.min_clearance, env->distance(slots.col(i)));
    c.min_spacing = std::min(c.min_spacing, util::closest_pair(slots));
    const GainRates rx = gain_rates(gain_x(sigma.r, sigma.alpha), vel.r, vel.alpha, acc.r, acc.alpha);
    const GainRates ry = gain_rates(gain_y(sigma.r, sigma.alpha), vel.r, vel.alpha, acc.r, acc.alpha);
    for (const Eigen::Vector2d& corner : corners) {
      c.max_speed =
          std::max(c.max_speed, (vel.p_W + Eigen::Vector3d(rx.d1 * corner.x(), ry.d1 * corner.y(), 0)).norm());
      c.max_acc = std::max(c.max_acc, (acc.p_W + Eigen::Vector3d(rx.d2 * corner.x(), ry.d2 * corner.y(), 0)).norm());
    }
  }
  return c;
}

traj::Trajectory hold_trajectory(const DvsHead& state, double a_max, std::int64_t t0_ns) {
  const double a = a_max > 0.0 && std::isfinite(a_max) ? a_max : 1.0;
  const Dvs from = Dvs::from_vector(state.col(0)), rate = Dvs::from_vector(state.col(1));
  const double T = std::max(1.0, 3.0 * rate.p_W.norm() / a);
  // Coming to rest from v within T under a quintic covers about v T / 2; r and alpha stop where
  // they are, so a hold never drives the scale through zero.
  const Dvs end{from.p_W + 0.5 * T * rate.p_W, from.r, from.alpha};
  traj::MincoN<Dvs::kDim> minco(state, rest_at(end), 1);
  minco.set_parameters(Eigen::MatrixXd(Dvs::kDim, 0), Eigen::VectorXd::Constant(1, T));
  return minco.trajectory(t0_ns);
}

Guidance::Guidance(GuidanceParams params) : params_(std::move(params)), search_(params_.search, params_.deform) {}

DvsPlan Guidance::plan(const GuidanceInput& in) {
  DvsPlan out;
  if (in.assignment) out.assignment_seq = in.assignment->seq;
  auto hold = [&](const std::string& reason) {
    spdlog::warn("guidance: {}; holding position", reason);
    out.status = PlanStatus::Hold;
    out.reason = reason;
    launched_ = true;  // else a DVS at rest whose quick launch grazes would hold for good
    if (in.state.allFinite()) out.trajectory = hold_trajectory(in.state, in.a_max, in.start_ns);
    last_.reset();
    return out;
  };
  const Dvs current = Dvs::from_vector(in.state.col(0));
  if (!in.state.allFinite() || !(current.r > 0.0) || !(current.alpha > 0.0))
    return hold("DVS state is non-finite or has r, alpha <= 0");
  if (!in.assignment) return hold("no assignment yet");
  const formation::Assignment& a = *in.assignment;
  if (a.slots.empty() || !(a.r > 0.0) || !(a.r0 > 0.0) || !(a.l_s >= 0.0)) return hold("empty or degenerate formation");
  if (!in.goal.allFinite()) return hold("non-finite goal");
  if (!(in.v_max > 0.0) || !(in.a_max > 0.0)) return hold("v_max and a_max must be > 0");
  const double clearance = params_.r_agent + params_.margin;
  if (in.env && in.env->distance(in.goal) < clearance) return hold("goal is inside or too close to an obstacle");
  if (last_ && last_->assignment_seq != a.seq) last_.reset();
  if (!last_) search_.reset();

  const auto start = Clock::now();
  // PAAS puts the undeformed formation at l_s up to rounding.
  const std::optional<Primitive> primitive =
      search_.search(current.p_W, in.goal, a, a.l_s * (1.0 - 1e-9), clearance, in.env);
  out.diagnostics.search_ms = ms_since(start);
  out.diagnostics.search = search_.stats();
  if (!primitive) {
    const SearchStats& st = out.diagnostics.search;
    return hold("no primitive passes the spacing and obstacle checks (" + std::to_string(st.candidates) +
                " candidates: " + std::to_string(st.rejected_collision) + " hit obstacles, " +
                std::to_string(st.rejected_sidestep) + " cannot step around them; " +
                std::to_string(st.rejected_spacing) + " variants break l_s)");
  }
  const double allowed = in.env ? std::min(clearance - params_.graze_slack, slot_clearance(a, current, *in.env)) : 0.0;
  try {
    // The time weight sets how hard the plan pushes against the speed limit; while the formation
    // waits for a member it must not push against the lowered one.
    const double v_max = speed_limit(in);
    OptimizerParams optimizer = params_.optimizer;
    optimizer.w_time *= (v_max / in.v_max) * (v_max / in.v_max);
    const double speed = Dvs::from_vector(in.state.col(1)).p_W.norm(), fade = params_.launch_fade * in.v_max;
    launched_ = launched_ || speed >= fade;
    if (!launched_) optimizer.w_time *= 1.0 + (params_.launch_gain - 1.0) * (1.0 - speed / fade);
    DvsPlan planned = optimize(in, *primitive, v_max, optimizer, true);
    // The penalties are sampled, so a plan can graze a wall corner between samples. Once more from
    // cold, sampled twice as densely with a stiffer clearance: the warm start would repeat the graze.
    const auto grazes = [&](const DvsPlan& p) {
      return in.env && !primitive->sidestep && p.diagnostics.check->min_clearance < allowed;
    };
    if (grazes(planned)) {
      OptimizerParams strict = optimizer;
      strict.samples_per_piece *= 2;
      strict.w_clearance *= 10.0;
      planned = optimize(in, *primitive, v_max, strict, false);
    }
    planned.diagnostics.search_ms = out.diagnostics.search_ms;
    planned.diagnostics.search = out.diagnostics.search;
    const PlanCheck& c = *planned.diagnostics.check;
    // The optimizer bounds r >= 0.9 min(r now, primitive r) and alpha >= 1 / kMaxStretch by penalties;
    // far below them (through zero, seen once in the gap benchmark) the plan is numerically broken.
    if (c.min_r < 0.25 * std::min(current.r, primitive->r) || c.min_alpha < 0.25 / kMaxStretch) {
      out.diagnostics = planned.diagnostics;
      return hold("optimized DVS collapses (r " + std::to_string(c.min_r) + " m, alpha " + std::to_string(c.min_alpha) +
                  ")");
    }
    if (grazes(planned)) {
      out.diagnostics = planned.diagnostics;
      return hold("optimized DVS comes within " + std::to_string(c.min_clearance) + " m of an obstacle");
    }
    last_ = planned;
    return planned;
  } catch (const std::exception& e) {  // a numerically singular MINCO system
    return hold(std::string("DVS optimization failed: ") + e.what());
  }
}

double Guidance::speed_limit(const GuidanceInput& in) const {
  if (!in.positions) return in.v_max;
  const formation::Assignment& a = *in.assignment;
  const Eigen::Matrix3Xd slots = slot_positions(a, Dvs::from_vector(in.state.col(0)));
  double lag = 0.0;
  for (std::size_t i = 0; i < a.slots.size(); ++i)
    if (const auto it = in.positions->find(a.slots[i].agent); it != in.positions->end())
      lag = std::max(lag, (it->second - slots.col(static_cast<Eigen::Index>(i))).norm());
  const double k = 1.0 - (lag - params_.wait_lag) / params_.wait_span;
  return in.v_max * std::clamp(k, params_.wait_floor, 1.0);
}

DvsPlan Guidance::optimize(const GuidanceInput& in, const Primitive& primitive, double v_max,
                           const OptimizerParams& optimizer, bool warm) {
  const formation::Assignment& a = *in.assignment;
  const Dvs from = Dvs::from_vector(in.state.col(0));
  const Dvs to = primitive.to_goal ? Dvs{in.goal, a.r, 1.0} : Dvs{primitive.end, primitive.r, primitive.alpha};
  const double length = (to.p_W - from.p_W).norm();
  const int M = std::clamp(static_cast<int>(std::ceil(length / params_.piece_length)), 2, 8);

  DvsPlan out;
  out.status = PlanStatus::Ok;
  out.assignment_seq = a.seq;
  out.primitive = primitive;
  // Waypoints on the primitive in its shape; durations from a cruise at half the speed limit.
  Eigen::MatrixXd q(Dvs::kDim, M - 1);
  for (int k = 1; k < M; ++k)
    q.col(k - 1) = Dvs{from.p_W + (to.p_W - from.p_W) * k / M, primitive.r, primitive.alpha}.to_vector();
  Eigen::VectorXd T = Eigen::VectorXd::Constant(M, std::max(0.3, length / M / (0.5 * v_max)));
  // Warm start: the rest of the last plan, resampled onto M pieces, when it followed the same primitive.
  if (warm && last_ && last_->primitive && last_->primitive->yaw == primitive.yaw &&
      last_->primitive->pitch == primitive.pitch && last_->primitive->variant == primitive.variant) {
    const traj::Trajectory& prev = last_->trajectory;
    const double t0 = prev.local_time(in.start_ns), remaining = prev.duration() - t0;
    if (t0 >= 0.0 && remaining > 0.1 * M) {
      for (int k = 1; k < M; ++k) q.col(k - 1) = prev.position(t0 + remaining * k / M);
      T.setConstant(remaining / M);
      out.diagnostics.warm_start = true;
    }
  }

  DvsLimits limits;
  const double speed = 1.0 - params_.speed_slack;
  limits.v_max = speed * v_max;
  limits.a_max = speed * in.a_max;
  // A fixed degree of freedom is bound to its value, so a DVS that starts elsewhere (at the swarm's
  // own scale, or after a leave) is brought there as fast as the contour limits allow.
  const Deformation& deform = params_.deform;
  limits.r_min = deform.scale ? 0.9 * std::min(from.r, primitive.r) : a.r;
  // Not above the assignment's r even when the DVS is larger (after a leave): a larger DVS costs
  // nothing in free space, so without the bound the receding horizon would put off shrinking forever.
  limits.r_max = deform.scale ? 1.005 * a.r : a.r;
  limits.alpha_min = deform.affine ? std::min(from.alpha, 1.0 / kMaxStretch) : 1.0;
  limits.alpha_max = deform.affine ? std::max(from.alpha, kMaxStretch) : 1.0;
  limits.l_s = a.l_s * (1.0 + params_.spacing_slack);
  limits.clearance = params_.r_agent + params_.margin + params_.optimizer_slack;
  // [decision] On the undeformed primitive (free space, after a gap, after a join) the DVS is pulled
  // to the formation's own shape all along, not only at the plan's end: the jerk-optimal return of
  // alpha spread over the whole receding horizon, so a formation stretched for a joiner stayed
  // stretched to the goal. triangle3's join recovery was under 3 s in 3 of 20 variants of its join
  // time and place without the pull (docs/decisions.md D30).
  if (primitive.r == a.r && primitive.alpha == 1.0) limits.shape = Eigen::Vector2d(a.r, 1.0);

  const auto start = Clock::now();
  // A second-tier primitive passes obstacles between the slots: the agents keep clear of them, and
  // a slot clearance term would only bend the DVS around every tree.
  const Environment* env = primitive.sidestep ? nullptr : in.env;
  // The bounds are penalties: for a baseline's fixed degree of freedom, stiff enough that the time
  // weight in use (the launch gain raises it) cannot buy speed by bending it.
  OptimizerParams bounded = optimizer;
  if (!deform.scale || !deform.affine)
    bounded.w_bounds *= 100.0 * std::max(1.0, optimizer.w_time / params_.optimizer.w_time);
  // The first guess's pieces take as long as a cruise at half the speed limit, which is many seconds
  // while the formation waits for a member (wait_floor). From a state that still accelerates, such
  // a long quintic swings r or alpha through zero, where the cost is undefined: up to 3 times, the
  // pieces are halved.
  DvsSolution solution;
  for (int shorter = 0;; ++shorter, T *= 0.5) {
    solution = optimize_dvs(in.state, rest_at(to), q, T, limits, a, env, bounded, in.start_ns);
    if (solution.result.status != traj::LbfgsStatus::NaN || shorter == 3) break;
  }
  out.diagnostics.optimize_ms = ms_since(start);
  out.diagnostics.lbfgs = solution.result.status;
  out.diagnostics.iterations = solution.result.iterations;
  out.trajectory = std::move(solution.trajectory);
  out.diagnostics.check = check_plan(out.trajectory, a, in.env, params_.check_dt);
  return out;
}

}  // namespace dg::guidance
