#include "metrics/metrics.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "util/close_pairs.hpp"
#include "util/percentile.hpp"

namespace dg::metrics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json number(const std::optional<double>& v) { return v ? number(*v) : nlohmann::json(nullptr); }

}  // namespace

MetricsRecorder::MetricsRecorder(sim::World world, double r_agent)
    : world_(std::move(world)),
      r_agent_(r_agent),
      min_obstacle_(kInf),
      min_agent_(kInf),
      sample_obstacle_(kInf),
      sample_agent_(kInf) {
  if (!(r_agent > 0.0) || !std::isfinite(r_agent))
    throw std::invalid_argument("MetricsRecorder: agent radius must be > 0");
}

void MetricsRecorder::add_sample(double t, const std::map<int, Eigen::Vector3d>& positions) {
  if (!std::isfinite(t)) throw std::invalid_argument("MetricsRecorder: non-finite sample time");
  if (last_t_) {
    // A tiny slack so a 100 Hz clock with rounding (0.01 ± 1 ulp) is accepted.
    if (!(t > *last_t_) || t - *last_t_ > kMaxSamplePeriod * (1.0 + 1e-9))
      throw std::invalid_argument("MetricsRecorder: samples must advance by at most 10 ms (>= 100 Hz)");
  }
  for (const auto& [id, p] : positions)
    if (!p.allFinite())
      throw std::invalid_argument("MetricsRecorder: non-finite position of agent " + std::to_string(id));
  last_t_ = t;

  std::set<int> out_of_bounds;
  for (const auto& [id, p] : positions)
    if (!world_.bounds().contains(p)) {
      out_of_bounds.insert(id);
      if (!out_of_bounds_.count(id)) ++outside_;
    }
  out_of_bounds_ = std::move(out_of_bounds);

  sample_obstacle_ = sample_agent_ = kInf;
  std::set<int> in_obstacle;
  for (const auto& [id, p] : positions) {
    const double d = world_.distance(p);
    sample_obstacle_ = std::min(sample_obstacle_, d);
    if (d < r_agent_) {
      in_obstacle.insert(id);
      if (!in_obstacle_.count(id)) ++counts_.obstacle;
    }
  }
  in_obstacle_ = std::move(in_obstacle);

  std::vector<int> ids;
  Eigen::Matrix3Xd points(3, positions.size());
  for (const auto& [id, p] : positions) {
    points.col(ids.size()) = p;
    ids.push_back(id);
  }
  std::vector<std::pair<int, int>> close;
  sample_agent_ = util::closest_pair(points, 2.0 * r_agent_, &close);
  std::set<std::pair<int, int>> in_contact;
  for (const auto& [i, j] : close) {
    const std::pair<int, int> pair{ids[i], ids[j]};  // i < j in map order: ids[i] < ids[j]
    in_contact.insert(pair);
    if (!in_contact_.count(pair)) ++counts_.agent;
  }
  in_contact_ = std::move(in_contact);
  min_obstacle_ = std::min(min_obstacle_, sample_obstacle_);
  min_agent_ = std::min(min_agent_, sample_agent_);
}

double diameter(const std::vector<Eigen::Vector3d>& points) {
  double L = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) L = std::max(L, (points[i] - points[j]).norm());
  return L;
}

FormationFit formation_error(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& d) {
  return formation_error(p, d, diameter(d));
}

FormationFit formation_error(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& d, double L) {
  if (p.size() != d.size()) throw std::invalid_argument("formation_error: positions and offsets differ in size");
  if (p.empty()) throw std::invalid_argument("formation_error: no agents");
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!p[i].allFinite() || !d[i].allFinite()) throw std::invalid_argument("formation_error: non-finite input");
  if (n == 1) return {0.0, 1.0, p[0] - d[0]};
  if (!(L > 0.0)) throw std::invalid_argument("formation_error: coincident offsets (L = 0)");

  // Weights 1/|residual| make each step the exact minimiser of a quadratic majorizer; the floor
  // keeps agents already in place (residual 0) from dividing by zero while pinning the fit to them.
  const double floor = 1e-12 * L;
  std::vector<double> w(n, 1.0);
  FormationFit fit;
  double best = kInf;
  for (int iter = 0; iter < 5000; ++iter) {
    const double wsum = std::accumulate(w.begin(), w.end(), 0.0);
    Eigen::Vector3d pbar = Eigen::Vector3d::Zero(), dbar = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      pbar += w[i] * p[i];
      dbar += w[i] * d[i];
    }
    pbar /= wsum;
    dbar /= wsum;
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      num += w[i] * (d[i] - dbar).dot(p[i] - pbar);
      den += w[i] * (d[i] - dbar).squaredNorm();
    }
    // The reduced objective in s is a convex quadratic, so clamping solves the s >= 0 problem.
    const double s = den > 0.0 ? std::max(0.0, num / den) : 0.0;
    const Eigen::Vector3d t = pbar - s * dbar;
    double f = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = (p[i] - s * d[i] - t).norm();
      f += r;
      w[i] = 1.0 / std::max(r, floor);
    }
    const double step = std::abs(s - fit.scale) * L + (t - fit.translation).norm();
    if (f < best) {
      best = f;
      fit.scale = s;
      fit.translation = t;
    }
    // Parameters settled to 1e-10·L; tighter is below the round-off at which the iteration cycles.
    if (iter > 0 && step < 1e-10 * L) break;
  }
  fit.error = best / (static_cast<double>(n) * L);
  return fit;
}

void FlightTimer::add(double t, const Eigen::Vector3d& centroid, double e_dist) {
  if ((centroid - goal_).norm() > kGoalTolerance) return;
  if (!t_goal_) t_goal_ = t;
  if (!t_f_ && e_dist < kFormedError) t_f_ = t;
}

void RecoveryTimer::event(double t, std::string kind, int n_before, int n_after) {
  recoveries_.push_back({t, std::move(kind), n_before, n_after, std::nullopt, std::nullopt, std::nullopt});
}

void RecoveryTimer::add(double t, double e_dist) {
  if (!(e_dist < kRealWorldFormedError)) return;
  for (Recovery& r : recoveries_) {
    if (t < r.t) continue;
    if (!r.real_world_seconds) r.real_world_seconds = t - r.t;
    if (!r.seconds && e_dist < kFormedError) r.seconds = t - r.t;
  }
}

void RecoveryTimer::add_scale(double t, double r, double r_target) {
  if (!(std::abs(r / r_target - 1.0) <= kScaleTolerance)) return;
  for (Recovery& rec : recoveries_)
    if (!rec.scale_seconds && t >= rec.t) rec.scale_seconds = t - rec.t;
}

void ComputeRecorder::add(const std::string& component, double ms) {
  if (!std::isfinite(ms) || ms < 0.0) throw std::invalid_argument("ComputeRecorder: bad duration for " + component);
  samples_[component].push_back(ms);
}

std::map<std::string, ComputeStats> ComputeRecorder::stats() const {
  std::map<std::string, ComputeStats> out;
  for (const auto& [name, v] : samples_) {
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    out[name] = {std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(sorted.size()),
                 util::nearest_rank(sorted, 0.5), util::nearest_rank(sorted, 0.99), sorted.back(), sorted.size()};
  }
  return out;
}

bool recovered(const Recovery& r, bool dvs_flew) { return r.seconds && (r.scale_seconds || !dvs_flew); }

std::vector<std::string> mission_failures(const CollisionCounts& c, int outside_bounds,
                                          const std::vector<Recovery>& recovery, bool dvs_flew,
                                          std::optional<double> t_goal, double time_limit) {
  std::vector<std::string> out;
  const auto episodes = [](int n, const char* what) { return std::to_string(n) + " " + what; };
  if (c.obstacle) out.push_back(episodes(c.obstacle, "obstacle collision(s)"));
  if (c.agent) out.push_back(episodes(c.agent, "agent collision(s)"));
  if (outside_bounds) out.push_back(episodes(outside_bounds, "time(s) a drone left the mission box"));
  for (const Recovery& r : recovery)
    if (!recovered(r, dvs_flew)) {
      char what[96];
      std::snprintf(what, sizeof what, "the %s at %.2f s (%d -> %d) never recovered %s", r.kind.c_str(), r.t,
                    r.n_before, r.n_after, r.seconds ? "its scale" : "its shape");
      out.emplace_back(what);
    }
  if (!t_goal)
    out.emplace_back("the swarm never formed at the goal");
  else if (*t_goal > time_limit)
    out.emplace_back("the swarm formed at the goal after the time limit");
  return out;
}

nlohmann::json to_json(const Summary& s) {
  nlohmann::json recovery = nlohmann::json::array();
  for (const Recovery& r : s.recovery)
    recovery.push_back({{"t", r.t},
                        {"kind", r.kind},
                        {"n_before", r.n_before},
                        {"n_after", r.n_after},
                        {"seconds", number(r.seconds)},
                        {"real_world_seconds", number(r.real_world_seconds)},
                        {"scale_seconds", number(r.scale_seconds)}});
  nlohmann::json scale = nlohmann::json::array();
  for (const ScaleSample& x : s.scale) scale.push_back({{"t", x.t}, {"r", x.r}, {"alpha", x.alpha}});
  nlohmann::json compute = nlohmann::json::object();
  for (const auto& [name, c] : s.compute)
    compute[name] = {{"mean_ms", c.mean_ms},
                     {"median_ms", c.median_ms},
                     {"p99_ms", c.p99_ms},
                     {"max_ms", c.max_ms},
                     {"calls", c.calls}};
  nlohmann::json refused = nlohmann::json::array();
  for (const RefusedEvent& e : s.refused_events)
    refused.push_back({{"t", e.t}, {"kind", e.kind}, {"agents", e.agents}, {"reason", e.reason}});
  nlohmann::json filter = nullptr;
  if (s.safety_filter)
    filter = {{"calls", s.safety_filter->calls},
              {"activations", s.safety_filter->activations},
              {"max_correction", s.safety_filter->max_correction}};
  return {{"success", s.success},
          {"failures", s.failures},
          {"collisions", {{"obstacle", s.collisions.obstacle}, {"agent", s.collisions.agent}}},
          {"outside_bounds", s.outside_bounds},
          {"min_obstacle_clearance", number(s.min_obstacle_clearance)},
          {"min_agent_distance", number(s.min_agent_distance)},
          {"t_f", number(s.t_f)},
          {"recovery", recovery},
          {"e_dist_final", number(s.e_dist_final)},
          {"scale", scale},
          {"compute", compute},
          {"safety_filter", filter},
          {"dropped_samples", s.dropped_samples},
          {"refused_events", refused},
          {"sim_seconds", s.sim_seconds},
          {"wall_seconds", s.wall_seconds}};
}

}  // namespace dg::metrics
