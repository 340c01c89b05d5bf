#pragma once
// The one definition of every mission metric (design.md §7), used by the closed-loop runner and every
// benchmark. Transport-free: the caller samples the flown trajectories and feeds positions.
//
// Conventions:
//   - Collision with an obstacle: agent centre closer than r_a to an obstacle surface, i.e.
//     World::distance(p) < r_a (ground truth; the ground is not an obstacle). Between agents: centre
//     distance < 2·r_a. Exactly r_a (2·r_a) is a touch, not a collision.
//   - Collisions are counted per episode: an agent (obstacle) or an unordered pair (agents) counts
//     once when it enters collision and again only after a collision-free sample. An agent missing
//     from a sample (it left) ends its episodes.
//   - Sampling: samples must come at >= 100 Hz (gaps <= kMaxSamplePeriod) so that brief contacts are
//     not stepped over; the recorder refuses coarser input rather than under-report.
//   - min_obstacle_clearance is min World::distance of an agent centre (collision below r_a);
//     min_agent_distance is the min centre-to-centre distance (collision below 2·r_a). Both are +inf
//     until there is something to measure.
#include "sim/world.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace dg::metrics {

inline constexpr double kMaxSamplePeriod = 0.01;  // [s]: 100 Hz
inline constexpr double kFormedError = 0.05;      // e_dist below which the swarm is "in formation"
// e_dist below which the paper's real-world join and leave count as recovered (V-D: "converges
// below the formation error threshold e_dist = 0.1 within 3 seconds"): a real vehicle's tracking
// error alone keeps a small formation's e_dist near kFormedError.
inline constexpr double kRealWorldFormedError = 0.1;
inline constexpr double kScaleTolerance = 0.02;  // |r / r_PAAS - 1| within which the DVS has its scale
inline constexpr double kGoalTolerance = 0.5;    // [m]: centroid distance that counts as at the goal

struct CollisionCounts {
  int obstacle = 0;  // agent episodes
  int agent = 0;     // pair episodes
};

class MetricsRecorder {
 public:
  // Throws std::invalid_argument unless r_agent > 0.
  MetricsRecorder(sim::World world, double r_agent);

  // Agent id -> centre position at mission time t [s]. t must increase by at most kMaxSamplePeriod
  // per call (std::invalid_argument otherwise, or on a non-finite position).
  void add_sample(double t, const std::map<int, Eigen::Vector3d>& positions);

  const CollisionCounts& collisions() const { return counts_; }
  // Episodes of a drone's centre outside the mission box (sim::World::bounds).
  int outside_bounds() const { return outside_; }
  double min_obstacle_clearance() const { return min_obstacle_; }
  double min_agent_distance() const { return min_agent_; }
  // The same two minima over the last sample only (+inf when it had nothing to measure).
  double sample_obstacle_clearance() const { return sample_obstacle_; }
  double sample_agent_distance() const { return sample_agent_; }
  std::optional<double> last_time() const { return last_t_; }

 private:
  sim::World world_;
  double r_agent_;
  std::optional<double> last_t_;
  CollisionCounts counts_;
  double min_obstacle_;
  double min_agent_;
  double sample_obstacle_, sample_agent_;
  int outside_ = 0;
  std::set<int> out_of_bounds_;               // agents outside the mission box now
  std::set<int> in_obstacle_;                 // agents in an obstacle episode
  std::set<std::pair<int, int>> in_contact_;  // pairs (a < b) in an agent episode
};

// e_dist = min_{s>0, t} (1/n) Σ_i ‖p_i − (s·d_i + t)‖ / L with d_i the assigned undeformed offsets
// (3-D, no rotation) and L the largest pairwise distance of the d_i. As design.md §7 writes it, s also
// scales the layer heights; pass the d_i at the assignment's own scale r so that flying the assigned
// slots exactly scores 0 for multi-layer shapes too.
struct FormationFit {
  double error = 0.0;  // e_dist
  double scale = 1.0;  // the minimising s (0 when the infimum is approached as s -> 0+)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};
// Sum of Euclidean norms, convex in (s, t): solved by majorize-minimize (iteratively reweighted least
// squares, each step the exact weighted least-squares (s, t) with s clamped >= 0), which decreases the
// objective monotonically. One agent gives 0. Throws std::invalid_argument on size mismatch, no
// agents, non-finite input, or n >= 2 coincident offsets (L = 0).
FormationFit formation_error(const std::vector<Eigen::Vector3d>& positions,
                             const std::vector<Eigen::Vector3d>& offsets);
// The same with L given: the caller that scores one set of offsets many times finds L once.
FormationFit formation_error(const std::vector<Eigen::Vector3d>& positions, const std::vector<Eigen::Vector3d>& offsets,
                             double L);
// L: the largest distance between two of the points (0 for fewer than two).
double diameter(const std::vector<Eigen::Vector3d>& points);

// Flight time t_f (paper V-B): first sample with the centroid within kGoalTolerance of the goal and
// e_dist < kFormedError. Reaching the goal (centroid only) is what mission success asks for.
class FlightTimer {
 public:
  explicit FlightTimer(Eigen::Vector3d goal) : goal_(std::move(goal)) {}
  void add(double t, const Eigen::Vector3d& centroid, double e_dist);
  std::optional<double> t_goal() const { return t_goal_; }
  std::optional<double> t_f() const { return t_f_; }

 private:
  Eigen::Vector3d goal_;
  std::optional<double> t_goal_, t_f_;
};

struct Recovery {
  double t = 0.0;    // event time [s]
  std::string kind;  // "join" | "leave"
  int n_before = 0, n_after = 0;
  std::optional<double> seconds;  // empty: never recovered
  // Until the DVS scale r first comes within kScaleTolerance of the new assignment's r. e_dist
  // does not depend on scale, so a swarm can be in shape (recovered) at a scale still growing or
  // shrinking toward PAAS's. Empty: never, or no DVS.
  std::optional<double> scale_seconds;
  std::optional<double> real_world_seconds;  // until e_dist < kRealWorldFormedError; empty: never
};

// Recovery time: from an event until e_dist < kFormedError. The caller feeds e_dist against the
// assignment current at each sample, so an event overtaken by another before recovering completes
// when the swarm first forms the latest assignment; each measures from its own event time.
class RecoveryTimer {
 public:
  void event(double t, std::string kind, int n_before, int n_after);
  void add(double t, double e_dist);
  // The DVS scale r at t against the current assignment's r_target, for scale_seconds.
  void add_scale(double t, double r, double r_target);
  const std::vector<Recovery>& recoveries() const { return recoveries_; }

 private:
  std::vector<Recovery> recoveries_;
};

struct ComputeStats {
  double mean_ms = 0.0, median_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
  std::size_t calls = 0;  // with mean_ms, where a run's wall time went
};
// Per component, per cycle wall time. Median and p99 are nearest-rank percentiles.
class ComputeRecorder {
 public:
  void add(const std::string& component, double ms);
  std::map<std::string, ComputeStats> stats() const;

 private:
  std::map<std::string, std::vector<double>> samples_;
};

struct ScaleSample {
  double t = 0.0, r = 0.0, alpha = 1.0;
};

// What the last-line filter did (safety::Guard), over every drone of a run.
struct FilterSummary {
  long calls = 0;               // control steps it saw
  long activations = 0;         // steps whose command it changed
  double max_correction = 0.0;  // m/s^2
};

struct RefusedEvent {
  double t = 0.0;
  std::string kind;  // join, leave
  std::vector<int> agents;
  std::string reason;
};

// Exactly the JSON the runner prints.
struct Summary {
  bool success = false;
  std::vector<std::string> failures;  // why not, one line each (mission_failures)
  CollisionCounts collisions;
  int outside_bounds = 0;  // MetricsRecorder::outside_bounds
  double min_obstacle_clearance = 0.0;
  double min_agent_distance = 0.0;
  std::optional<double> t_f;
  std::vector<Recovery> recovery;
  double e_dist_final = 0.0;
  std::vector<ScaleSample> scale;
  std::map<std::string, ComputeStats> compute;
  std::optional<FilterSummary> safety_filter;  // none: no filter flew (ideal vehicles, or switched off)
  // Samples refused on arrival, by topic and reason (dg-record: invalid samples its readers
  // dropped, by msgs::name(Invalid), and maps it could not decode); empty in process, where nothing
  // arrives over the wire.
  std::map<std::string, std::map<std::string, std::uint64_t>> dropped_samples;
  // Events that changed nothing (formation::Membership: refused, or naming only present joiners or
  // unknown leavers), with why: they need no recovery.
  std::vector<RefusedEvent> refused_events;
  double sim_seconds = 0.0, wall_seconds = 0.0;
};

// Why a mission failed, one line each; none: it succeeded. A mission succeeds with no collision of
// either kind, no drone outside the mission box, every event recovered — in shape and, where a DVS
// flew, at the new assignment's scale — and the swarm formed at the goal within the time limit.
std::vector<std::string> mission_failures(const CollisionCounts& collisions, int outside_bounds,
                                          const std::vector<Recovery>& recovery, bool dvs_flew,
                                          std::optional<double> t_goal, double time_limit);
// In shape and, where a DVS flew, at its scale: when an event counts as recovered.
bool recovered(const Recovery& r, bool dvs_flew);

// Non-finite numbers and empty optionals become null (JSON has no infinity).
nlohmann::json to_json(const Summary& summary);

}  // namespace dg::metrics
