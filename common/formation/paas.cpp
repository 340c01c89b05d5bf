#include "formation/paas.hpp"

#include "formation/assignment.hpp"
#include "limits/limits.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace dg::formation {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

bool positive(double x) { return x > 0 && std::isfinite(x); }

std::string ids_text(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return "[" + s + "]";
}

// Agent ids name one agent each: non-negative and distinct.
void check_ids(const std::vector<int>& ids) {
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty() && sorted.front() < 0)
    throw FormationError("agent id " + std::to_string(sorted.front()) + " is negative");
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end()) throw FormationError("agent id " + std::to_string(*dup) + " is repeated");
}

// The l_min of the header: weighted minimum xy distance at scale r0.
double weighted_min_distance(const std::vector<Slot>& slots, double l_s, double r0) {
  double l_min = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < slots.size(); ++a) {
    for (std::size_t b = a + 1; b < slots.size(); ++b) {
      const Vector3d d = slots[a].offset - slots[b].offset;
      const double dz = std::abs(d.z());
      if (dz >= l_s) continue;
      const double weight = dz == 0 ? 1.0 : l_s / std::sqrt(l_s * l_s - dz * dz);
      l_min = std::min(l_min, d.head<2>().norm() * weight);
    }
  }
  return std::isinf(l_min) ? 2 * r0 : l_min;
}

}  // namespace

std::vector<int> allocate_layers(const std::vector<double>& areas, int n) {
  const int k = static_cast<int>(areas.size());
  if (n < 1) throw FormationError("need at least one agent, got " + std::to_string(n));
  if (n < k)
    throw FormationError(std::to_string(n) + " agents cannot fill " + std::to_string(k) +
                         " layers (at least one agent per layer)");
  double total = 0;
  for (int i = 0; i < k; ++i) {
    if (!positive(areas[i])) throw FormationError("layer " + std::to_string(i) + " has zero area");
    total += areas[i];
  }
  std::vector<int> count(k);
  std::vector<double> remainder(k);
  int left = n;
  for (int i = 0; i < k; ++i) {
    const double quota = n * areas[i] / total;
    count[i] = static_cast<int>(std::floor(quota));
    remainder[i] = quota - count[i];
    left -= count[i];
  }
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return remainder[a] > remainder[b]; });
  for (int i = 0; i < left; ++i) ++count[order[i % k]];
  for (int i = 0; i < k; ++i) {
    if (count[i] > 0) continue;
    --*std::max_element(count.begin(), count.end());  // n ≥ k: the largest has at least two
    count[i] = 1;
  }
  return count;
}

Formation make_formation(const Shape& shape, int n, const FormationParams& params) {
  if (!positive(params.r_agent)) throw FormationError("agent radius r_a must be > 0");
  if (!(params.h >= 1) || !std::isfinite(params.h)) throw FormationError("safety factor h must be >= 1");
  if (!positive(params.r0)) throw FormationError("reference scale r0 must be > 0");
  if (!(params.width >= 0.0) || !std::isfinite(params.width)) throw FormationError("desired width must be >= 0");
  const auto& layers = shape.layers();
  std::vector<double> areas;
  for (const ShapeLayer& layer : layers) areas.push_back(area(layer.region));
  const std::vector<int> counts = allocate_layers(areas, n);

  Formation f;
  f.r0 = params.r0;
  f.l_s = 2 * params.h * params.r_agent;
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const double z = layers[k].z;
    Cvt cvt;
    try {
      cvt = lloyd(shape.unit_region(k), counts[k], params.lloyd);
    } catch (const FormationError& e) {
      throw FormationError("shape '" + shape.name() + "' layer " + std::to_string(k) + ": " + e.what());
    }
    for (const Vector2d& u : cvt.points)
      f.slots.push_back({-1, static_cast<int>(k), Vector3d(f.r0 * u.x(), f.r0 * u.y(), z), shape.to_shape(u)});
    f.layers.push_back({z, areas[k], counts[k]});
    f.energy += cvt.energy;
  }
  // The DVS centre p_W is the slots' centroid (decisions.md D44): the metrics, the start formation
  // and PAAS's first placement all take a swarm's place as its drones' centroid, so a DVS at the
  // goal is a swarm at the goal whatever the shape. Taken about the circumscribed circle's centre
  // and mid-height, the offsets put the drones' centroid 0.64 m beside the DVS centre for a half
  // disc of 8, and 0.17 m below it for the frustum of 12.
  Vector3d centroid = Vector3d::Zero();
  for (const Slot& slot : f.slots) centroid += slot.offset;
  centroid /= static_cast<double>(f.slots.size());
  for (Slot& slot : f.slots) slot.offset -= centroid;
  for (LayerSummary& layer : f.layers) layer.z -= centroid.z();
  f.l_min = weighted_min_distance(f.slots, f.l_s, f.r0);
  if (!(f.l_min > 1e-12 * f.r0))
    throw FormationError("shape '" + shape.name() + "': two slots coincide in xy on layers closer than l_s = " +
                         std::to_string(f.l_s) + " m; no scale separates them (increase d_z)");
  f.r = f.r0 * f.l_s / f.l_min;
  if (params.width > 0.0 && y_extent(f) > 0.0) f.r = std::max(f.r, scale_for_width(f, params.width));
  return f;
}

double y_extent(const Formation& formation) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Slot& slot : formation.slots) {
    lo = std::min(lo, slot.offset.y());
    hi = std::max(hi, slot.offset.y());
  }
  return hi > lo ? hi - lo : 0.0;
}

double scale_for_width(const Formation& formation, double width) {
  const double extent = y_extent(formation);
  if (!(extent > 0.0)) throw std::invalid_argument("scale_for_width: the formation has no extent across y");
  return width * formation.r0 / extent;
}

double converged_energy(const Shape& shape, int n, const FormationParams& params) {
  std::vector<double> areas;
  for (const ShapeLayer& layer : shape.layers()) areas.push_back(area(layer.region));
  const std::vector<int> counts = allocate_layers(areas, n);
  double energy = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    LloydParams full = params.lloyd;
    full.grid_offset = lloyd(shape.unit_region(k), counts[k], params.lloyd).grid_offset;
    full.tolerance = 0;
    full.max_iterations = std::numeric_limits<int>::max();
    energy += lloyd(shape.unit_region(k), counts[k], full).energy;
  }
  return energy;
}

Vector3d slot_world(const Formation& formation, const Slot& slot, const DvsState& dvs) {
  return Dvs{dvs.p_W, dvs.r.value_or(formation.r), dvs.alpha}.slot(slot.offset, formation.r0);
}

double min_spacing(const Formation& formation) {
  const Vector3d scale = Dvs{Vector3d::Zero(), formation.r, 1.0}.gain(formation.r0);
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < formation.slots.size(); ++a)
    for (std::size_t b = a + 1; b < formation.slots.size(); ++b)
      d = std::min(d, (formation.slots[a].offset - formation.slots[b].offset).cwiseProduct(scale).norm());
  return d;
}

Assignment assign(Formation formation, const std::vector<int>& agents, const std::vector<Vector3d>& positions,
                  const DvsState& dvs) {
  if (agents.size() != positions.size())
    throw FormationError(std::to_string(agents.size()) + " agents but " + std::to_string(positions.size()) +
                         " positions");
  check_ids(agents);
  for (std::size_t i = 0; i < agents.size(); ++i)
    if (!positions[i].allFinite())
      throw FormationError("position of agent " + std::to_string(agents[i]) + " is not finite");
  if (!dvs.p_W.allFinite()) throw FormationError("DVS centroid p_W is not finite");
  if (!positive(dvs.alpha)) throw FormationError("DVS stretch alpha must be > 0");
  if (dvs.r && !positive(*dvs.r)) throw FormationError("DVS scale r must be > 0");

  const auto n = static_cast<Eigen::Index>(agents.size());
  const auto m = static_cast<Eigen::Index>(formation.slots.size());
  std::vector<Vector3d> world;
  for (const Slot& slot : formation.slots) world.push_back(slot_world(formation, slot, dvs));
  CostMatrix cost(n, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) cost(i, j) = (world[j] - positions[i]).squaredNorm();
  const std::vector<int> slot_of = solve_assignment(cost);
  for (Eigen::Index i = 0; i < n; ++i)
    if (slot_of[i] >= 0) formation.slots[slot_of[i]].agent = agents[i];
  std::stable_sort(formation.slots.begin(), formation.slots.end(), [](const Slot& a, const Slot& b) {
    return (a.agent < 0) != (b.agent < 0) ? b.agent < 0 : a.agent < b.agent;
  });
  Assignment out;
  static_cast<Formation&>(out) = std::move(formation);
  return out;
}

Assignment solve_paas(const Shape& shape, const std::vector<int>& agents, const std::vector<Vector3d>& positions,
                      const DvsState& dvs, const FormationParams& params) {
  return assign(make_formation(shape, static_cast<int>(agents.size()), params), agents, positions, dvs);
}

Paas::Paas(Shape shape, FormationParams params) : shape_(std::move(shape)), params_(std::move(params)) {}

void Membership::check(const SwarmEvent& event) const {
  const bool join = event.kind == SwarmEvent::Kind::Join;
  if (event.agents.size() > static_cast<std::size_t>(limits::kMaxEventAgents))
    throw FormationError(limits::too_many(double(event.agents.size()), limits::kMaxEventAgents, "agents"));
  check_ids(event.agents);
  for (int id : event.agents)
    if (id > limits::kMaxAgentId)
      throw FormationError("agent id " + std::to_string(id) + " is above the limit of " +
                           std::to_string(limits::kMaxAgentId));
  if (!join) return;
  if (event.positions.size() != event.agents.size())
    throw FormationError(std::to_string(event.agents.size()) + " agents but " + std::to_string(event.positions.size()) +
                         " positions");
  std::size_t members = agents_.size();
  for (std::size_t i = 0; i < event.agents.size(); ++i) {
    const std::string name = "position of agent " + std::to_string(event.agents[i]);
    if (!event.positions[i].allFinite()) throw FormationError(name + " is not finite");
    for (int axis = 0; axis < 3; ++axis)
      if (!limits::within(event.positions[i][axis], limits::kMaxCoordinate))
        throw FormationError(
            limits::outside(name + "." + "xyz"[axis], event.positions[i][axis], limits::kMaxCoordinate));
    members += agents_.count(event.agents[i]) == 0;
  }
  if (members > static_cast<std::size_t>(limits::kMaxAgents))
    throw FormationError("the swarm would have " + limits::too_many(double(members), limits::kMaxAgents, "agents"));
}

Membership::Outcome Membership::apply(const SwarmEvent& event) {
  using Kind = Outcome::Kind;
  if (!applied_.insert(event.id).second) return {Kind::Repeated, {}, "already applied"};
  last_event_id_ = event.id;
  try {
    check(event);
  } catch (const FormationError& e) {
    return {Kind::Refused, {}, e.what()};
  }
  const bool join = event.kind == SwarmEvent::Kind::Join;
  std::vector<int> changed, ignored;
  for (std::size_t i = 0; i < event.agents.size(); ++i) {
    const int id = event.agents[i];
    if (join == (agents_.count(id) > 0)) {
      ignored.push_back(id);
    } else {
      changed.push_back(id);
      if (join)
        agents_.emplace(id, event.positions[i]);
      else
        agents_.erase(id);
    }
  }
  const std::string why = ignored.empty() ? "" : (join ? "already present: " : "unknown: ") + ids_text(ignored);
  if (changed.empty()) return {Kind::Unchanged, {}, why};
  return {Kind::Applied, std::move(changed), why};
}

bool Paas::apply(const SwarmEvent& event) {
  using Kind = Membership::Outcome::Kind;
  const bool join = event.kind == SwarmEvent::Kind::Join;
  const std::string what = "paas: event " + std::to_string(event.id) + " (" + (join ? "join" : "leave") + ")";
  const Membership::Outcome out = members_.apply(event);
  switch (out.kind) {
    case Kind::Repeated:
      spdlog::info("{}: already applied, ignored", what);
      return false;
    case Kind::Refused:
      ++refused_;
      spdlog::warn("{}: refused, nothing changed: {}", what, out.reason);
      return false;
    case Kind::Unchanged:
      spdlog::warn("{}: {}, nothing changed", what, out.reason);
      return false;
    case Kind::Applied:
      if (!out.reason.empty()) spdlog::warn("{}: {} ignored", what, out.reason);
      spdlog::info("{}: {} {} -> {} agents", what, join ? "joined" : "left", ids_text(out.changed),
                   members_.agents().size());
      return true;
  }
  return false;
}

void Paas::set_shape(Shape shape, double width) {
  if (!(width >= 0.0) || !std::isfinite(width)) throw FormationError("desired width must be >= 0");
  if (width > limits::kMaxWidth)
    throw FormationError("desired width " + limits::number(width) + " m is above the limit of " +
                         limits::number(limits::kMaxWidth) + " m");
  spdlog::info("paas: shape '{}' -> '{}' ({} layers, width {} m)", shape_.name(), shape.name(), shape.layers().size(),
               width);
  shape_ = std::move(shape);
  params_.width = width;
}

const Assignment& Paas::recompute(const std::map<int, Vector3d>& positions, const std::optional<DvsState>& given_dvs,
                                  const std::set<int>& without) {
  std::vector<int> ids;
  std::vector<Vector3d> current;
  for (const auto& [id, last] : members_.agents()) {
    if (without.count(id)) continue;
    const auto given = positions.find(id);
    ids.push_back(id);
    current.push_back(given == positions.end() ? last : given->second);
  }
  if (ids.empty()) throw FormationError("no agents to assign");
  DvsState dvs;
  if (given_dvs) {
    dvs = *given_dvs;
  } else {
    for (const Vector3d& p : current) dvs.p_W += p / static_cast<double>(current.size());
  }
  Assignment next = solve_paas(shape_, ids, current, dvs, params_);  // throws before any change
  next.seq = assignment_ ? assignment_->seq + 1 : 1;
  next.last_event_id = members_.last_event_id();
  for (std::size_t i = 0; i < ids.size(); ++i) members_.moved(ids[i], current[i]);
  assignment_ = std::move(next);

  std::string counts;
  for (const LayerSummary& l : assignment_->layers) counts += (counts.empty() ? "" : ", ") + std::to_string(l.count);
  double motion = 0;  // the minimized objective, Σ‖slot − p_i‖²
  for (const Slot& s : assignment_->slots)
    motion += (slot_world(*assignment_, s, dvs) - members_.agents().at(s.agent)).squaredNorm();
  spdlog::info(
      "paas: assignment {}: {} agents on '{}', r = {:.3f} m, l_min = {:.4f}, agents per layer [{}], "
      "total squared motion {:.3f} m²",
      assignment_->seq, ids.size(), shape_.name(), assignment_->r, assignment_->l_min, counts, motion);
  return *assignment_;
}

std::vector<int> Paas::agents() const {
  std::vector<int> ids;
  for (const auto& entry : members_.agents()) ids.push_back(entry.first);
  return ids;
}

}  // namespace dg::formation
