#include "msgs/validate.hpp"

#include <cmath>
#include <set>

#include "limits/limits.hpp"

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "FormationShape.h"
#include "MissionGoal.h"
#include "OccupancyMap.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "SwarmEvent.h"

namespace dg::msgs {

namespace {

static_assert(msg::MAX_AGENT_ID == limits::kMaxAgentId, "the wire's id bound is the limits table's");

// Collects the first problem found and its class; later checks are skipped once one failed.
class Check {
 public:
  bool ok() const { return reason_.empty(); }
  std::string result(Invalid* why) const {
    if (why) *why = kind_;
    return reason_;
  }
  void require(bool cond, const std::string& what, Invalid kind = Invalid::Malformed) {
    if (ok() && !cond) reason_ = what, kind_ = kind;
  }
  void finite(double v, const std::string& name) {
    require(std::isfinite(v), name + " is not finite", Invalid::NotFinite);
  }
  void finite(const msg::Vec3& v, const std::string& name) {
    finite(v.x(), name + ".x");
    finite(v.y(), name + ".y");
    finite(v.z(), name + ".z");
  }
  // Finite and within the coordinate limit, which a reader knows without the mission's own box.
  void coordinate(double v, const std::string& name, double bound, const std::string& unit = "m") {
    finite(v, name);
    require(limits::within(v, bound), limits::outside(name, v, bound, unit), Invalid::BeyondLimit);
  }
  void position(const msg::Vec3& v, const std::string& name, double bound = limits::kMaxCoordinate) {
    coordinate(v.x(), name + ".x", bound);
    coordinate(v.y(), name + ".y", bound);
    coordinate(v.z(), name + ".z", bound);
  }
  void at_most(double v, double bound, const std::string& name) {
    require(v <= bound, name + " = " + limits::number(v) + " is above the limit of " + limits::number(bound),
            Invalid::BeyondLimit);
  }
  void count(std::size_t n, int bound, const std::string& what, const std::string& where = "") {
    require(n <= static_cast<std::size_t>(bound),
            (where.empty() ? "" : where + ": ") + limits::too_many(double(n), bound, what), Invalid::BeyondLimit);
  }
  void agent_id(int id, const std::string& name) {
    require(id >= 0 && id <= limits::kMaxAgentId,
            name + " = " + std::to_string(id) + " is outside [0, " + std::to_string(limits::kMaxAgentId) + "]",
            Invalid::BadId);
  }
  void header(const msg::Header& h) {
    require(h.sender() >= msg::SENDER_MIN && h.sender() <= limits::kMaxAgentId,
            "header.sender = " + std::to_string(h.sender()) + " is not an agent or service id", Invalid::BadId);
    require(h.seq() >= 1, "header.seq must start at 1");
  }
  // Piecewise polynomial: durations > 0 and finite, coeffs = 6 * dims per piece, all finite.
  void pieces(const std::vector<double>& durations, const std::vector<double>& coeffs, int dims,
              std::size_t max_pieces) {
    require(!durations.empty(), "durations is empty");
    require(durations.size() <= max_pieces, "more than " + std::to_string(max_pieces) + " pieces",
            Invalid::BeyondLimit);
    require(coeffs.size() == durations.size() * 6 * dims, "coeffs has " + std::to_string(coeffs.size()) +
                                                              " values, expected " +
                                                              std::to_string(durations.size() * 6 * dims));
    for (std::size_t i = 0; ok() && i < durations.size(); ++i)
      require(std::isfinite(durations[i]) && durations[i] > 0.0,
              "durations[" + std::to_string(i) + "] must be finite and > 0");
    for (std::size_t i = 0; ok() && i < coeffs.size(); ++i) finite(coeffs[i], "coeffs[" + std::to_string(i) + "]");
  }

 private:
  std::string reason_;
  Invalid kind_ = Invalid::None;
};

}  // namespace

std::string validate(const msg::Odometry& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.agent_id(m.agent(), "agent");
  c.position(m.position(), "position");
  c.finite(m.velocity(), "velocity");
  c.finite(m.acceleration(), "acceleration");
  c.finite(m.yaw(), "yaw");
  return c.result(why);
}

std::string validate(const msg::PointCloud& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.agent_id(m.agent(), "agent");
  c.position(m.origin(), "origin");
  c.require(m.points().size() <= static_cast<std::size_t>(msg::MAX_CLOUD_POINTS),
            std::to_string(m.points().size()) + " points, more than " + std::to_string(msg::MAX_CLOUD_POINTS),
            Invalid::BeyondLimit);
  for (std::size_t i = 0; c.ok() && i < m.points().size(); ++i) {
    const auto& p = m.points()[i];
    const auto in = [](float v) { return limits::within(v, limits::kMaxCoordinate); };
    c.require(
        in(p.x()) && in(p.y()) && in(p.z()),
        "points[" + std::to_string(i) + "] is not finite or outside ±" + limits::number(limits::kMaxCoordinate) + " m",
        Invalid::BeyondLimit);
  }
  return c.result(why);
}

std::string validate(const msg::AgentTrajectory& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.agent_id(m.agent(), "agent");
  c.pieces(m.durations(), m.coeffs(), 3, msg::MAX_TRAJ_PIECES);
  return c.result(why);
}

std::string validate(const msg::DvsTrajectory& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.pieces(m.durations(), m.coeffs(), 5, msg::MAX_TRAJ_PIECES);
  return c.result(why);
}

std::string validate(const msg::OccupancyMap& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.position(m.min(), "min", limits::kMaxWorldCoordinate);
  c.position(m.max(), "max", limits::kMaxWorldCoordinate);
  c.require(m.min().x() < m.max().x() && m.min().y() < m.max().y() && m.min().z() < m.max().z(),
            "min must be below max on every axis");
  c.require(std::isfinite(m.resolution()) && m.resolution() > 0.0, "resolution must be finite and > 0");
  c.require(!m.octree().empty(), "octree is empty");
  return c.result(why);
}

std::string validate(const msg::SwarmEvent& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.require(m.event_id() != 0, "event_id must not be 0", Invalid::BadId);
  c.require(m.kind() == msg::JOIN || m.kind() == msg::LEAVE, "kind is neither JOIN nor LEAVE");
  c.require(!m.agents().empty(), "agents is empty");
  c.count(m.agents().size(), limits::kMaxEventAgents, "agents");
  std::set<int> seen;
  for (std::size_t i = 0; c.ok() && i < m.agents().size(); ++i) {
    c.agent_id(m.agents()[i], "agents[" + std::to_string(i) + "]");
    c.require(seen.insert(m.agents()[i]).second, "agent " + std::to_string(m.agents()[i]) + " listed twice",
              Invalid::BadId);
  }
  if (m.kind() == msg::JOIN) {
    c.require(m.positions().size() == m.agents().size(), "JOIN needs one position per agent");
    for (std::size_t i = 0; c.ok() && i < m.positions().size(); ++i)
      c.position(m.positions()[i], "positions[" + std::to_string(i) + "]");
  } else {
    c.require(m.positions().empty(), "LEAVE carries no positions");
  }
  return c.result(why);
}

std::string validate(const msg::FormationShape& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.require(!m.layers().empty(), "no layers");
  c.count(m.layers().size(), limits::kMaxLayers, "layers");
  c.finite(m.width(), "width");
  c.require(!(m.width() < 0.0), "negative width");
  c.at_most(m.width(), limits::kMaxWidth, "width");
  auto ring = [&c](const msg::Ring& r, const std::string& name) {
    c.require(r.points().size() >= 3 && r.points().size() <= static_cast<std::size_t>(limits::kMaxVertices),
              name + " needs 3 to " + std::to_string(limits::kMaxVertices) + " points", Invalid::BeyondLimit);
    for (std::size_t i = 0; c.ok() && i < r.points().size(); ++i) {
      const std::string point = name + "[" + std::to_string(i) + "]";
      c.coordinate(r.points()[i].x(), point + ".x", limits::kMaxShapeCoordinate, "shape units");
      c.coordinate(r.points()[i].y(), point + ".y", limits::kMaxShapeCoordinate, "shape units");
    }
  };
  for (std::size_t l = 0; c.ok() && l < m.layers().size(); ++l) {
    const auto& layer = m.layers()[l];
    const std::string name = "layers[" + std::to_string(l) + "]";
    c.finite(layer.z(), name + ".z");
    ring(layer.outer(), name + ".outer");
    c.count(layer.holes().size(), limits::kMaxHoles, "holes", name);
    for (std::size_t h = 0; c.ok() && h < layer.holes().size(); ++h)
      ring(layer.holes()[h], name + ".holes[" + std::to_string(h) + "]");
  }
  return c.result(why);
}

std::string validate(const msg::FormationAssignment& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.require(m.seq() >= 1, "seq must start at 1");
  for (double v : {m.r0(), m.r(), m.l_min(), m.l_s()})
    c.require(std::isfinite(v) && v > 0.0, "r0, r, l_min and l_s must be finite and > 0");
  c.count(m.slots().size(), limits::kMaxAgents, "slots");
  std::set<int> seen;
  for (std::size_t i = 0; c.ok() && i < m.slots().size(); ++i) {
    const auto& s = m.slots()[i];
    const std::string name = "slots[" + std::to_string(i) + "]";
    c.agent_id(s.agent(), name + ".agent");
    c.require(seen.insert(s.agent()).second, "agent " + std::to_string(s.agent()) + " has two slots", Invalid::BadId);
    c.require(s.layer() >= 0 && s.layer() < limits::kMaxLayers, name + ".layer out of range");
    c.finite(s.offset(), name + ".offset");
  }
  return c.result(why);
}

std::string validate(const msg::MissionGoal& m, Invalid* why) {
  Check c;
  c.header(m.header());
  c.position(m.position(), "position");
  c.require(std::isfinite(m.v_max()) && m.v_max() > 0.0, "v_max must be finite and > 0");
  c.at_most(m.v_max(), limits::kMaxSpeed, "v_max");
  c.require(std::isfinite(m.a_max()) && m.a_max() > 0.0, "a_max must be finite and > 0");
  c.at_most(m.a_max(), limits::kMaxAcceleration, "a_max");
  return c.result(why);
}

const char* name(Invalid why) {
  switch (why) {
    case Invalid::None:
      return "valid";
    case Invalid::Malformed:
      return "malformed";
    case Invalid::NotFinite:
      return "not finite";
    case Invalid::BeyondLimit:
      return "beyond a limit";
    case Invalid::BadId:
      return "bad id";
  }
  return "?";
}

}  // namespace dg::msgs
