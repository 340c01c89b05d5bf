#include "px4/bridge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "util/clock.hpp"

namespace dg::px4 {

namespace S = px4_msgs::msg::VehicleStatus_Constants;

std::string problem(const BridgeParams& p) {
  for (double x : {p.warmup_s, p.command_retry_s, p.plan_timeout_s, p.status_timeout_s, p.clock_window_s})
    if (!(x > 0) || !std::isfinite(x)) return "every px4.bridge time must be > 0 s";
  return "";
}

const char* to_string(Bridge::Phase p) {
  switch (p) {
    case Bridge::Phase::Waiting:
      return "waiting for PX4";
    case Bridge::Phase::Warming:
      return "streaming the heartbeat";
    case Bridge::Phase::Engaging:
      return "asking for offboard and arming";
    case Bridge::Phase::Engaged:
      return "flying the plan";
    case Bridge::Phase::Left:
      return "left";
  }
  return "?";
}

std::string nav_state_name(int nav_state) {
  switch (nav_state) {
    case S::NAVIGATION_STATE_POSCTL:
      return "position";
    case S::NAVIGATION_STATE_AUTO_LOITER:
      return "hold";
    case S::NAVIGATION_STATE_OFFBOARD:
      return "offboard";
    case S::NAVIGATION_STATE_AUTO_LAND:
      return "land";
    default:
      return "nav_state " + std::to_string(nav_state);
  }
}

Bridge::Bridge(const BridgeParams& params, int system_id, Command on_leave)
    : params_(params), system_id_(system_id), on_leave_(on_leave), clock_(params.clock_window_s) {
  if (const std::string p = problem(params); !p.empty()) throw std::invalid_argument(p);
  if (system_id < 1 || system_id > 255) throw std::invalid_argument("a MAVLink system id is in [1, 255]");
  if (on_leave != Command::Hold && on_leave != Command::Land)
    throw std::invalid_argument("on a LEAVE the bridge tells PX4 to hold or to land");
}

DroneState Bridge::on_odometry(const WorldPose& pose, std::uint64_t published_us, std::int64_t heard_ns) {
  clock_.observe(published_us, heard_ns);
  pose_ = pose;
  const bool flying = phase_ == Phase::Engaged && !holding_;
  return {pose.p, pose.v, flying ? feed_forward_ : Eigen::Vector3d::Zero(), pose.yaw,
          clock_.to_mission_ns(pose.sample_us)};
}

void Bridge::on_status(const px4_msgs::msg::VehicleStatus& m, std::int64_t heard_ns) {
  clock_.observe(m.timestamp(), heard_ns);
  status_ = m;
  status_ns_ = heard_ns;
}

void Bridge::on_plan(traj::Trajectory plan, std::int64_t heard_ns) {
  // A plan covers every time from its start: those starting no earlier are superseded.
  plans_.erase(
      std::remove_if(plans_.begin(), plans_.end(), [&](const Plan& p) { return p.plan.t0_ns() >= plan.t0_ns(); }),
      plans_.end());
  plans_.push_back({std::move(plan), heard_ns});
  newest_plan_ns_ = heard_ns;
}

const Bridge::Plan* Bridge::current(std::int64_t now_ns) {
  while (plans_.size() >= 2 && plans_[1].plan.t0_ns() <= now_ns) plans_.erase(plans_.begin());
  return !plans_.empty() && plans_.front().plan.t0_ns() <= now_ns ? &plans_.front() : nullptr;
}

BridgeOutput Bridge::leave(std::string reason) {
  phase_ = Phase::Left;
  left_reason_ = reason;
  BridgeOutput out;
  out.leave = std::move(reason);
  return out;
}

BridgeOutput Bridge::tick(std::int64_t now_ns) {
  BridgeOutput out;
  if (phase_ == Phase::Left) return out;
  if (swarm_left_) {
    // Handed back only if the bridge had asked PX4 for anything; before that PX4 is the pilot's.
    if (phase_ == Phase::Engaging || phase_ == Phase::Engaged) {
      out.commands.push_back(command(on_leave_, system_id_, clock_.to_px4_us(now_ns)));
      out.command_kinds.push_back(on_leave_);
    }
    phase_ = Phase::Left;
    left_reason_ = "the swarm's LEAVE";
    return out;
  }
  if (phase_ == Phase::Waiting) {
    if (!pose_ || !status_ || !clock_.synced()) return out;
    phase_ = Phase::Warming;
    warm_ns_ = now_ns;
    hold_at_ = pose_->p;
    yaw_ = pose_->yaw;
  }
  const double silent_s = 1e-9 * static_cast<double>(now_ns - status_ns_);
  if (silent_s > params_.status_timeout_s) {
    char reason[64];
    std::snprintf(reason, sizeof reason, "PX4 silent: no VehicleStatus for %.2f s", silent_s);
    return leave(reason);
  }
  const bool armed = status_->arming_state() == S::ARMING_STATE_ARMED;
  const bool offboard = status_->nav_state() == S::NAVIGATION_STATE_OFFBOARD;
  if (phase_ == Phase::Engaged) {
    if (!armed) return leave("PX4 disarmed");
    if (status_->failsafe()) return leave("PX4 failsafe (" + nav_state_name(status_->nav_state()) + ")");
    if (!offboard) return leave("PX4 left offboard for " + nav_state_name(status_->nav_state()));
  }
  if (phase_ == Phase::Warming && now_ns - warm_ns_ >= util::to_ns(params_.warmup_s)) {
    phase_ = Phase::Engaging;
    next_command_ns_ = now_ns;
  }
  const std::uint64_t stamp = clock_.to_px4_us(now_ns);
  if (phase_ == Phase::Engaging) {
    if (armed && offboard) {
      phase_ = Phase::Engaged;
      engaged_ns_ = now_ns;
    } else if (now_ns >= next_command_ns_) {
      // Offboard first, then arming in it, as PX4's own offboard example asks.
      for (const Command c : {Command::Offboard, Command::Arm})
        if ((c == Command::Offboard && !offboard) || (c == Command::Arm && !armed)) {
          out.commands.push_back(command(c, system_id_, stamp));
          out.command_kinds.push_back(c);
        }
      next_command_ns_ = now_ns + util::to_ns(params_.command_retry_s);
    }
  }
  out.heartbeat = heartbeat(stamp);
  const Plan* plan = phase_ == Phase::Engaged ? current(now_ns) : nullptr;
  const bool fresh = plan && now_ns <= plan->plan.t0_ns() + util::to_ns(plan->plan.duration()) &&
                     now_ns - newest_plan_ns_ <= util::to_ns(params_.plan_timeout_s);
  if (fresh) {
    Plan& p = plans_.front();
    if (!p.flown) {
      p.flown = true;
      const std::int64_t flyable = std::max({p.heard_ns, p.plan.t0_ns(), engaged_ns_});
      stats_.plan_wait_ms.push_back(1e-6 * static_cast<double>(now_ns - flyable));
    }
    holding_ = false;
    out.setpoint = follow(p.plan, now_ns, yaw_, stamp);
    feed_forward_ = p.plan.acceleration(std::clamp(p.plan.local_time(now_ns), 0.0, p.plan.duration()));
    ++stats_.followed;
  } else {
    if (!holding_) {
      holding_ = true;
      hold_at_ = pose_->p;
      ++stats_.holds;
    }
    out.setpoint = hold(hold_at_, yaw_, stamp);
    feed_forward_.setZero();
    ++stats_.held;
  }
  ++stats_.setpoints;
  return out;
}

}  // namespace dg::px4
