#pragma once
// PAAS — partitioning and assignment (paper III-A, design.md §4.1): what a shape becomes for n agents,
// and which agent flies which slot.
//
// Notation (DVS, paper III-B): dvs.hpp, where the DVS (p_W, r, α) places a slot's undeformed offset
// p_ic, given at the reference scale r0. Offsets are p_ic = (r0·u_x, r0·u_y, z) − c with u the Lloyd
// point in the unit-circumradius shape (shape.hpp), z the layer's height and c the mean of those
// points over every slot: the slots' centroid is the DVS centre p_W (decisions.md D44), where the
// metrics find the swarm. The layer heights (downwash slices, metres) never scale.
//
// Scale. l_s = 2·h·r_a is the safety spacing and r = r0·l_s/l_min, so r does not depend on r0: it is
// the formation's circumscribed radius in metres for this count. l_min is the minimum over slot pairs
// of their xy distance at scale r0, weighted by l_s/√(l_s² − Δz²) for a pair on layers Δz < l_s
// apart and ignored when Δz ≥ l_s (a cross-layer pair is then safe at any scale). Same-layer pairs
// have weight 1, so with the default d_z = 1 m ≥ l_s = 0.6 m l_min is exactly the minimum same-layer
// distance; in general this is the smallest r at which every 3-D slot distance is ≥ l_s. With no
// constraining pair (one agent, or one per layer ≥ l_s apart) l_min = 2·r0, so r = l_s/2 = h·r_a.
//
// Layers get agents in proportion to their area by the largest-remainder method, at least one each.
#include "formation/dvs.hpp"
#include "formation/lloyd.hpp"
#include "formation/shape.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace dg::formation {

struct FormationParams {
  double r_agent = 0.2;  // r_a: agent radius [m]
  double h = 1.5;        // safety factor h ≥ 1 of l_s = 2·h·r_a
  double r0 = 1.0;       // reference scale of the offsets p_ic (any value > 0; r is independent of it)
  // Desired y-extent of the slot centres [m]; 0: the smallest safe scale. The scale is never below
  // the safe one, so a width too small for the count is widened (a real swarm keeps its spacing).
  double width = 0.0;
  LloydParams lloyd;
};

struct LayerSummary {
  double z;     // offset of the layer from the slots' centroid [m], as in Slot::offset.z()
  double area;  // in the shape's own units²
  int count;    // agents on the layer
};

struct Slot {
  int agent = -1;            // agent id; -1 until assigned
  int layer = 0;             // index into layers
  Eigen::Vector3d offset;    // p_ic: undeformed offset from the slots' centroid at scale r0
  Eigen::Vector2d shape_xy;  // the same point in the shape's own coordinates
};

struct Formation {
  double r0 = 1.0;      // reference scale of the offsets
  double r = 0.0;       // DVS scale for this count: circumscribed radius [m]
  double l_min = 0.0;   // minimum (weighted) slot distance at scale r0
  double l_s = 0.0;     // safety spacing [m]
  double energy = 0.0;  // total discrete CVT energy of the layers (unit-circumradius coordinates)
  std::vector<LayerSummary> layers;
  std::vector<Slot> slots;  // layer by layer
};

struct Assignment : Formation {
  std::uint64_t seq = 0;            // +1 on every new assignment
  std::uint64_t last_event_id = 0;  // id of the last event applied before it (Paas)
};

// Where the slots are when the assignment cost ‖slot_j(world) − p_i‖² is evaluated.
struct DvsState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // DVS centroid
  std::optional<double> r;                        // DVS scale; empty: the new formation's own r
  double alpha = 1.0;                             // affine stretch
};

// Largest-remainder apportionment of n to layers ∝ areas, then ≥ 1 per layer (taken from the
// largest). Throws FormationError if n < number of layers, n < 1 or an area is not > 0.
std::vector<int> allocate_layers(const std::vector<double>& areas, int n);

// Partition + scale: depends only on the shape, n and params (never on agent positions).
Formation make_formation(const Shape& shape, int n, const FormationParams& params = {});

// The y-extent of the slot offsets at scale r0 (0 for one slot or a line along x).
double y_extent(const Formation& formation);
// The scale r at which the undeformed formation spans `width` across y. Throws std::invalid_argument
// when the slots have no extent across y.
double scale_for_width(const Formation& formation, double width);

// Reference of the "energy within 1 %" quality target: the CVT energy of the same Lloyd runs as
// make_formation (same seeds) taken to full convergence (tolerance 0).
double converged_energy(const Shape& shape, int n, const FormationParams& params = {});

// The slot on the DVS `dvs` (dvs.hpp), at r = dvs.r or else the formation's own.
Eigen::Vector3d slot_world(const Formation& formation, const Slot& slot, const DvsState& dvs);

// Smallest 3-D distance between slots at scale r, α = 1 (≥ l_s by construction); +inf for one slot.
double min_spacing(const Formation& formation);

// Exact minimum of Σ‖slot(world) − p_i‖² over agent-to-slot matchings; agents[i] is at positions[i].
// With more slots than agents some slots keep agent -1; with more agents some get no slot.
// Slots are returned sorted by agent id (unassigned last). Throws FormationError on bad input
// (non-finite position or DVS state, α or r ≤ 0, repeated or negative id, size mismatch).
Assignment assign(Formation formation, const std::vector<int>& agents, const std::vector<Eigen::Vector3d>& positions,
                  const DvsState& dvs = {});

// Full PAAS for n = agents.size(): make_formation + assign.
Assignment solve_paas(const Shape& shape, const std::vector<int>& agents, const std::vector<Eigen::Vector3d>& positions,
                      const DvsState& dvs = {}, const FormationParams& params = {});

struct SwarmEvent {
  enum class Kind { Join, Leave };
  std::uint64_t id = 0;  // unique per event: an id seen before is never applied again
  Kind kind = Kind::Join;
  std::vector<int> agents;
  std::vector<Eigen::Vector3d> positions;  // Join only: where each new agent is
  std::string reason{};                    // why, for people and for kReasonPlannerLost
};

// SwarmEvent::reason of a LEAVE that dg-paas inferred from a drone's silence: the drone may still
// fly (its host stalled), so unlike a commanded LEAVE it stays an obstacle while its plans come.
inline constexpr const char* kReasonPlannerLost = "liveliness lost";
// SwarmEvent::reason of the LEAVE dg-paas announces for a joiner that never sent a plan: as
// kReasonPlannerLost, it may yet come.
inline constexpr const char* kReasonNeverHeard = "never heard";
// SwarmEvent::reason of the JOIN dg-paas announces when a drone so taken as gone is heard again.
inline constexpr const char* kReasonPlannerBack = "planner back";
// A LEAVE dg-paas inferred (kReasonPlannerLost, kReasonNeverHeard), not one commanded.
inline bool inferred_leave(const SwarmEvent& e) {
  return e.kind == SwarmEvent::Kind::Leave && (e.reason == kReasonPlannerLost || e.reason == kReasonNeverHeard);
}

// Who is in the formation, changed by events under one rule, which PAAS applies and the mission
// meter applies again to the same events, so that the verdict knows which events PAAS took, which
// changed nothing and which it refused, without PAAS having to say.
class Membership {
 public:
  struct Outcome {
    enum class Kind { Applied, Unchanged, Refused, Repeated };
    Kind kind = Kind::Applied;
    std::vector<int> changed;  // Applied: who joined or left
    std::string reason;        // Unchanged, Refused: why, for the log and metrics.json
  };

  // Each event id once, in the order given. Already present joiners and unknown leavers change
  // nothing. An event that is malformed or beyond the limits (limits/limits.hpp: an id out of range
  // or repeated, a position not finite or beyond the coordinate limit, a size mismatch, a JOIN that
  // would make the swarm larger than the agent limit) is refused whole: it never enters the agent
  // set, where it would fail every later recompute and with it every later LEAVE.
  Outcome apply(const SwarmEvent& event);

  const std::map<int, Eigen::Vector3d>& agents() const { return agents_; }  // id -> last known position
  void moved(int id, const Eigen::Vector3d& p) { agents_.at(id) = p; }
  std::uint64_t last_event_id() const { return last_event_id_; }  // of the last event told

 private:
  void check(const SwarmEvent& event) const;  // throws FormationError: why the event is refused

  std::map<int, Eigen::Vector3d> agents_;
  std::set<std::uint64_t> applied_;  // event ids seen
  std::uint64_t last_event_id_ = 0;
};

// The stateful, transport-free step that dg-paas and the in-process runner wrap. Inputs (agent set,
// shape) change through apply() and set_shape(); the output changes only through recompute(),
// which computes into a temporary and commits it whole, so a failure leaves every state unchanged.
class Paas {
 public:
  explicit Paas(Shape shape, FormationParams params = {});

  // Membership::apply, logged; a refusal is counted (refused()). Returns whether the agent set
  // changed.
  bool apply(const SwarmEvent& event);
  // Takes effect at the next recompute(); width as in FormationParams. Throws FormationError,
  // changing nothing, for a bad width.
  void set_shape(Shape shape, double width);

  // A new assignment (seq + 1) for the current agents but those `without` a slot. `positions`
  // gives current positions (e.g. from trajectories); an agent not listed keeps its last known one
  // (its join position at first); ids that are not current agents are ignored. Throws
  // FormationError, changing nothing, on a non-finite position, no agents or fewer agents than
  // layers. Slots are placed by `dvs`; without one (no DVS flies yet) at the agents' centroid,
  // undeformed at the new scale.
  const Assignment& recompute(const std::map<int, Eigen::Vector3d>& positions = {},
                              const std::optional<DvsState>& dvs = std::nullopt, const std::set<int>& without = {});

  const std::optional<Assignment>& assignment() const { return assignment_; }
  std::vector<int> agents() const;  // sorted ids
  bool is_agent(int id) const { return members_.agents().count(id) > 0; }
  const Shape& shape() const { return shape_; }
  std::size_t refused() const { return refused_; }  // events refused by apply()

 private:
  Shape shape_;
  FormationParams params_;
  Membership members_;
  std::size_t refused_ = 0;
  std::optional<Assignment> assignment_;
};

}  // namespace dg::formation
