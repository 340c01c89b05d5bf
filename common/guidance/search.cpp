#include "guidance/search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "guidance/dvs.hpp"

namespace dg::guidance {

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Variant {
  double r, alpha;
};

// Sample points of the unit body ellipsoid for c_o: the centre and two shells of 3 x 8 points.
const std::vector<Eigen::Vector3d>& unit_body_samples() {
  static const std::vector<Eigen::Vector3d> points = [] {
    std::vector<Eigen::Vector3d> p{Eigen::Vector3d::Zero()};
    for (double rho : {0.5, 1.0})
      for (double theta : {-0.25 * M_PI, 0.0, 0.25 * M_PI})
        for (int b = 0; b < 8; ++b) {
          const double phi = 2.0 * M_PI * b / 8;
          p.emplace_back(rho * std::cos(theta) * std::cos(phi), rho * std::cos(theta) * std::sin(phi),
                         rho * std::sin(theta));
        }
    return p;
  }();
  return points;
}

// c_d (search.hpp): the squared mean distance, relative to r_a, each slot moves from the undeformed
// formation to the variant; z never scales.
double deformation_cost(const formation::Formation& formation, double r, double alpha) {
  // How far a slot moves per unit of its offset, from the undeformed formation to the variant.
  const Eigen::Vector3d moved = Dvs{Eigen::Vector3d::Zero(), r, alpha}.gain(formation.r0) -
                                Dvs{Eigen::Vector3d::Zero(), formation.r, 1.0}.gain(formation.r0);
  double sum = 0.0;
  for (const formation::Slot& slot : formation.slots) sum += moved.cwiseProduct(slot.offset).head<2>().norm();
  const double mean = sum / (static_cast<double>(formation.slots.size()) * formation.r);
  return mean * mean;
}

bool same_primitive(const Primitive& a, const Primitive& b) {
  return a.yaw == b.yaw && a.pitch == b.pitch && a.variant == b.variant;
}

}  // namespace

double tightest_scale(const formation::Formation& formation, const std::vector<std::pair<int, int>>& pairs,
                      double alpha, double l_s, double r_hi) {
  if (slot_spacing(formation, pairs, r_hi, alpha) < l_s) return r_hi;
  double lo = 0.0, hi = r_hi;  // spacing grows with r: bisect on the feasible side
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (slot_spacing(formation, pairs, mid, alpha) >= l_s ? hi : lo) = mid;
  }
  return hi;
}

std::optional<Primitive> PrimitiveSearch::search(const Eigen::Vector3d& p_W, const Eigen::Vector3d& goal,
                                                 const formation::Formation& formation, double l_s, double clearance,
                                                 const Environment* env) {
  stats_ = {};
  const double goal_distance = (goal - p_W).norm();
  const double length = std::min(params_.horizon + params_.horizon_per_r * formation.r, goal_distance);
  const Eigen::Vector3d goal_dir =
      goal_distance > 1e-9 ? Eigen::Vector3d((goal - p_W) / goal_distance) : Eigen::Vector3d::UnitX();
  const double yaw0 = std::atan2(goal_dir.y(), goal_dir.x()), pitch0 = std::asin(std::clamp(goal_dir.z(), -1.0, 1.0));

  const std::vector<std::pair<int, int>> pairs = neighbour_pairs(formation);
  std::vector<Variant> variants;
  const std::vector<double> undeformed{1.0};
  for (double alpha : deform_.affine ? params_.alphas : undeformed) {
    for (double k : deform_.scale ? params_.scales : undeformed) variants.push_back({k * formation.r, alpha});
    if (deform_.scale)
      variants.push_back(
          {tightest_scale(formation, pairs, alpha, (1.0 + params_.spacing_slack) * l_s, formation.r), alpha});
  }
  // The body's vertical extent: the slots' layers and l_s / 2 beyond them (z never scales), about
  // their middle, which is off p_W when the layers hold unequal counts (decisions.md D44).
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (const formation::Slot& slot : formation.slots) {
    z_lo = std::min(z_lo, slot.offset.z());
    z_hi = std::max(z_hi, slot.offset.z());
  }
  const Eigen::Vector3d body_centre(0.0, 0.0, 0.5 * (z_lo + z_hi));
  const double z_half = 0.5 * (z_hi - z_lo + l_s);

  auto occupied_fraction = [&](const Variant& v, const Eigen::Vector3d& end) {
    if (!env) return 0.0;
    // A circle of radius r (at unit reference scale) about p_W under the variant's slot map: the
    // circumscribed circle for a centred shape, shifted to the slots' centroid for another
    // (decisions.md D44). It only scores; valid() checks every slot's clearance.
    Eigen::Vector3d axes = Dvs{Eigen::Vector3d::Zero(), v.r, v.alpha}.gain(1.0);
    axes.z() = z_half;
    const int n = std::max(2, static_cast<int>(std::ceil(length / 0.75))) + 1;
    int hits = 0;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d c = p_W + body_centre + (end - p_W) * (static_cast<double>(k) / (n - 1));
      for (const Eigen::Vector3d& u : unit_body_samples()) hits += env->occupied(c + axes.cwiseProduct(u));
    }
    return static_cast<double>(hits) / (n * unit_body_samples().size());
  };
  // Smallest slot distance to obstacles for the DVS `dvs`.
  auto slot_distance = [&](const Dvs& dvs) {
    double d = std::numeric_limits<double>::infinity();
    for (const formation::Slot& slot : formation.slots)
      d = std::min(d, env->distance(dvs.slot(slot.offset, formation.r0)));
    return d;
  };
  // Slots keep clearance + clearance_slack along the primitive, or at least what they have at its
  // start when that is less (the optimizer flies closer than the search asks, and a DVS in a gap
  // must still find a way out), never less than the clearance. The slots move rigidly, so with every
  // slot d - threshold beyond the threshold the next d - threshold of travel is safe (the distance is
  // 1-Lipschitz): sphere tracing.
  auto valid = [&](const Primitive& c) {
    if (!env) return true;
    const double start = slot_distance(Dvs{p_W, c.r, c.alpha});
    if (start < clearance) return false;
    const double threshold = std::min(clearance + params_.clearance_slack, start);
    for (double t = std::min(length, params_.step);; t = std::min(length, t + params_.step)) {
      const double d = slot_distance(Dvs{p_W + t * c.direction, c.r, c.alpha}) - threshold;
      if (d < 0.0) return false;
      if (t >= length) break;
      t += d;
    }
    // A primitive to the goal ends in the undeformed formation there.
    return !c.to_goal || slot_distance(Dvs{c.end, formation.r, 1.0}) >= threshold;
  };
  // The second tier (see search.hpp), sampled at fixed steps: a blocked slot needs a free side step.
  auto can_step_aside = [&](const Eigen::Matrix3Xd& slots, Eigen::Index i, const Eigen::Vector3d& side) {
    for (double e = 0.1; e <= params_.sidestep + 1e-9; e += 0.1)
      for (double sign : {1.0, -1.0}) {
        const Eigen::Vector3d q = slots.col(i) + sign * e * side;
        if (env->distance(q) < clearance) continue;
        bool spaced = true;
        for (Eigen::Index j = 0; j < slots.cols() && spaced; ++j)
          spaced = j == i || (q - slots.col(j)).norm() >= params_.sidestep_spacing * l_s;
        if (spaced) return true;
      }
    return false;
  };
  auto valid_sidestep = [&](const Primitive& c) {
    if (!env) return true;
    const Eigen::Vector3d flat(c.direction.x(), c.direction.y(), 0.0);
    const Eigen::Vector3d side =
        flat.norm() > 1e-6 ? Eigen::Vector3d(-flat.y(), flat.x(), 0.0).normalized() : Eigen::Vector3d::UnitY();
    const int n = static_cast<int>(formation.slots.size());
    const int steps = std::max(1, static_cast<int>(std::ceil(length / params_.sidestep_sample)));
    double limit = params_.max_sidestep_fraction * n;
    std::vector<int> blocked;
    for (int k = 0; k <= steps; ++k) {
      const bool end = k == steps && c.to_goal;
      const Eigen::Vector3d centre = end ? c.end : Eigen::Vector3d(p_W + length * k / steps * c.direction);
      const Eigen::Matrix3Xd slots =
          slot_positions(formation, end ? Dvs{centre, formation.r, 1.0} : Dvs{centre, c.r, c.alpha});
      blocked.clear();
      for (int i = 0; i < n; ++i)
        if (env->distance(slots.col(i)) < clearance) blocked.push_back(i);
      // As in the first tier, a DVS that already has more slots among obstacles (the first sample is
      // its start) must still find a way out: up to that many may stay blocked. Otherwise a tree
      // mapped late inside a halted formation held it there for good (forest-random; docs/decisions.md D1).
      if (k == 0) limit = std::max(limit, static_cast<double>(blocked.size()));
      if (static_cast<double>(blocked.size()) > limit) return false;
      for (const int i : blocked)
        if (!can_step_aside(slots, i, side)) return false;
    }
    return true;
  };

  // Candidates carry the cost without c_o; c_o (the expensive part) is added only to valid ones, in
  // order of the partial cost, until a partial cost exceeds the cheapest complete one.
  std::vector<Primitive> candidates;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const Variant& var = variants[v];
    if (slot_spacing(formation, pairs, var.r, var.alpha) < l_s) {
      ++stats_.rejected_spacing;
      continue;
    }
    const double c_d = deformation_cost(formation, var.r, var.alpha);
    for (std::size_t j = 0; j < params_.pitch_deg.size(); ++j)
      for (std::size_t i = 0; i < params_.yaw_deg.size(); ++i) {
        const double yaw = yaw0 + params_.yaw_deg[i] * kDeg;
        const double pitch = std::clamp(pitch0 + params_.pitch_deg[j] * kDeg, -0.5 * M_PI, 0.5 * M_PI);
        Primitive c;
        c.yaw = static_cast<int>(i);
        c.pitch = static_cast<int>(j);
        c.variant = static_cast<int>(v);
        c.direction =
            Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
        c.to_goal = params_.yaw_deg[i] == 0.0 && params_.pitch_deg[j] == 0.0 && length == goal_distance;
        c.end = c.to_goal ? goal : Eigen::Vector3d(p_W + length * c.direction);
        c.r = var.r;
        c.alpha = var.alpha;
        c.cost = params_.w_d * c_d + params_.w_e * (1.0 - c.direction.dot(goal_dir));
        candidates.push_back(c);
      }
  }
  stats_.candidates = static_cast<int>(candidates.size());
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Primitive& a, const Primitive& b) { return a.cost < b.cost; });
  auto complete = [&](Primitive c) {
    c.cost += params_.w_o * occupied_fraction({c.r, c.alpha}, c.end);
    return c;
  };
  auto pick = [&](auto&& is_valid, int& rejected, bool sidestep) {
    std::optional<Primitive> best;
    for (const Primitive& c : candidates) {
      if (best && c.cost >= best->cost) break;
      if (!is_valid(c)) {
        ++rejected;
        continue;
      }
      Primitive scored = complete(c);
      scored.sidestep = sidestep;
      if (!best || scored.cost < best->cost) best = scored;
    }
    // A primitive that ends at the goal is never kept waiting for one that does not: the hysteresis
    // floor is worth more than a mild stretch, which then stayed on to the goal and rested there.
    const bool leaves_the_goal = best && last_ && best->to_goal && !last_->to_goal;
    if (best && last_ && last_->sidestep == sidestep && !same_primitive(*best, *last_) && !leaves_the_goal) {
      const auto kept = std::find_if(candidates.begin(), candidates.end(),
                                     [&](const Primitive& c) { return same_primitive(c, *last_); });
      if (kept != candidates.end()) {
        Primitive previous = complete(*kept);
        previous.sidestep = sidestep;
        if (previous.cost <= best->cost * (1.0 + params_.hysteresis) + params_.hysteresis_floor && is_valid(previous))
          best = previous;
      }
    }
    return best;
  };
  std::optional<Primitive> best = pick(valid, stats_.rejected_collision, false);
  if (!best) best = pick(valid_sidestep, stats_.rejected_sidestep, true);
  last_ = best;
  return best;
}

}  // namespace dg::guidance
