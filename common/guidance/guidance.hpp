#pragma once
// The DVS guidance step that dg-guidance runs at 5 Hz [paper III-B/C, design.md §4.3–4.4]: primitive
// search, then the 5-D MINCO optimization from the DVS state at the plan's start time to the chosen
// primitive's end (or the goal in the undeformed formation), warm-started from the last plan.
//
// Three clearances keep the stages from fighting: the search keeps slots `clearance_slack` beyond the
// checked clearance r_a + margin, the optimizer penalizes below `optimizer_slack` beyond it, and the
// plan is checked against the clearance itself. Spacing has no such room at the assignment's own
// scale (PAAS puts it exactly at l_s): the search uses l_s itself and the optimizer a small relative
// `spacing_slack`, whose pull at the undeformed end state is negligible.
#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "formation/paas.hpp"
#include "guidance/dvs.hpp"
#include "guidance/environment.hpp"
#include "guidance/optimizer.hpp"
#include "guidance/search.hpp"
#include "traj/lbfgs.hpp"
#include "traj/trajectory.hpp"

namespace dg::guidance {

struct GuidanceParams {
  SearchParams search;
  Deformation deform;  // all on: DVS; off: the gap benchmark's baselines (search.hpp)
  OptimizerParams optimizer;
  double r_agent = 0.2;  // r_a
  double margin;         // slots keep r_a + margin from obstacles
  // m a finished plan may dip under r_a + margin and still be flown (the agents keep r_a from
  // obstacles on their own). A DVS already under it must not get closer still.
  double graze_slack;
  double optimizer_slack;  // m of clearance the optimizer adds (the search: search.clearance_slack)
  double spacing_slack;    // relative spacing the optimizer adds to l_s
  double speed_slack;      // the optimizer aims at (1 - this) v_max, a_max: sampling overshoots
  double piece_length;     // m of path per MINCO piece
  double check_dt;         // s between the checked samples of a plan
  // Formation feedback (as in virtual structures since Lewis & Tan): the DVS slows down while its
  // slowest member lags, so a drone held up by trees or a joiner far away is waited for instead of
  // chasing a slot that runs off. Speed limit x1 up to wait_lag m of lag, falling linearly to
  // wait_floor at wait_lag + wait_span.
  double wait_lag, wait_span, wait_floor;
  // Launch gain: from rest the DVS plans with w_T g, g = 1 + (launch_gain - 1)(1 - v / (launch_fade v_max)),
  // until it first reaches launch_fade v_max. Only on the first launch: a DVS that slows later
  // (for a joiner, a straggler, a hold) starts again at the plain w_T, and so does one that held
  // before its first launch.
  double launch_gain, launch_fade;
};

struct GuidanceInput {
  std::int64_t start_ns = 0;        // the plan starts here (slightly in the future: compute + link delay)
  DvsHead state = DvsHead::Zero();  // sigma, sigma', sigma'' at start_ns (e.g. state_at(last plan))
  const formation::Assignment* assignment = nullptr;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  double v_max = 2.0, a_max = 7.0;
  const Environment* env = nullptr;  // null: free space (no map yet)
  // Where the assigned agents are at start_ns (agent id -> position), for the formation feedback;
  // null or missing agents: no waiting for them.
  const std::map<int, Eigen::Vector3d>* positions = nullptr;
};

// What a plan does over its first `span` seconds (all of it by default), sampled about every dt
// (design.md §7 quantities; clearance +inf without an environment, spacing +inf for one slot).
struct PlanCheck {
  double min_clearance;  // slot distance to obstacles
  double min_spacing;    // between any two slots
  double max_speed;      // of the slots (their hull's corners)
  double max_acc;
  double min_r, min_alpha;  // of the DVS itself

  // The worst of both, field by field: what a series of plans flew at its worst.
  PlanCheck worst(const PlanCheck& o) const {
    return {std::min(min_clearance, o.min_clearance),
            std::min(min_spacing, o.min_spacing),
            std::max(max_speed, o.max_speed),
            std::max(max_acc, o.max_acc),
            std::min(min_r, o.min_r),
            std::min(min_alpha, o.min_alpha)};
  }
};
PlanCheck check_plan(const traj::Trajectory& dvs, const formation::Formation& formation, const Environment* env,
                     double dt, double span = std::numeric_limits<double>::infinity());

enum class PlanStatus {
  Ok,    // searched and optimized
  Hold,  // bad input or no safe plan: brake to rest where we are (see reason)
};

struct DvsPlan {
  PlanStatus status = PlanStatus::Hold;
  std::string reason;           // why it holds
  traj::Trajectory trajectory;  // 5-D sigma(t) from start_ns; empty only for a non-finite state
  std::uint64_t assignment_seq = 0;
  std::optional<Primitive> primitive;
  struct Diagnostics {
    double search_ms = 0.0, optimize_ms = 0.0;
    SearchStats search;
    traj::LbfgsStatus lbfgs = traj::LbfgsStatus::Converged;
    int iterations = 0;
    bool warm_start = false;
    std::optional<PlanCheck> check;
  } diagnostics;
};

// A brake-to-rest trajectory from the state (one quintic piece), stamped t0_ns.
traj::Trajectory hold_trajectory(const DvsHead& state, double a_max, std::int64_t t0_ns);

class Guidance {
 public:
  explicit Guidance(GuidanceParams params);
  // One planning cycle. Never throws on bad input: it logs and returns a Hold plan.
  DvsPlan plan(const GuidanceInput& input);
  const GuidanceParams& params() const { return params_; }

 private:
  DvsPlan optimize(const GuidanceInput& input, const Primitive& primitive, double v_max,
                   const OptimizerParams& optimizer, bool warm);
  double speed_limit(const GuidanceInput& input) const;  // v_max after the formation feedback

  GuidanceParams params_;
  PrimitiveSearch search_;
  std::optional<DvsPlan> last_;  // warm start and hysteresis, for last_->assignment_seq
  bool launched_ = false;        // the DVS has reached launch_fade v_max or held once
};

}  // namespace dg::guidance
