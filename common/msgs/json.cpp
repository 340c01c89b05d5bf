#include "msgs/json.hpp"

#include <nlohmann/json.hpp>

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

using nlohmann::json;

namespace {
json vec(const msg::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
json header(const msg::Header& h) { return {{"sender", h.sender()}, {"seq", h.seq()}, {"stamp_ns", h.stamp_ns()}}; }
json ring(const msg::Ring& r) {
  json out = json::array();
  for (const auto& p : r.points()) out.push_back(json::array({p.x(), p.y()}));
  return out;
}
}  // namespace

json to_json(const msg::Odometry& m) {
  return {{"header", header(m.header())},          {"agent", m.agent()},
          {"position", vec(m.position())},         {"velocity", vec(m.velocity())},
          {"acceleration", vec(m.acceleration())}, {"yaw", m.yaw()}};
}

json to_json(const msg::PointCloud& m) {
  json points = json::array();
  for (const auto& p : m.points()) points.push_back(json::array({p.x(), p.y(), p.z()}));
  return {{"header", header(m.header())}, {"agent", m.agent()}, {"origin", vec(m.origin())}, {"points", points}};
}

json to_json(const msg::AgentTrajectory& m) {
  return {{"header", header(m.header())},
          {"agent", m.agent()},
          {"start_ns", m.start_ns()},
          {"durations", m.durations()},
          {"coeffs", m.coeffs()}};
}

json to_json(const msg::DvsTrajectory& m) {
  return {{"header", header(m.header())},
          {"assignment_seq", m.assignment_seq()},
          {"start_ns", m.start_ns()},
          {"durations", m.durations()},
          {"coeffs", m.coeffs()}};
}

json to_json(const msg::OccupancyMap& m) {
  return {{"header", header(m.header())}, {"min", vec(m.min())},          {"max", vec(m.max())},
          {"resolution", m.resolution()}, {"insertions", m.insertions()}, {"octree_bytes", m.octree().size()}};
}

json to_json(const msg::SwarmEvent& m) {
  json positions = json::array();
  for (const auto& p : m.positions()) positions.push_back(vec(p));
  return {
      {"header", header(m.header())}, {"event_id", m.event_id()}, {"kind", m.kind() == msg::JOIN ? "JOIN" : "LEAVE"},
      {"agents", m.agents()},         {"positions", positions},   {"reason", m.reason().to_string()}};
}

json to_json(const msg::FormationShape& m) {
  json layers = json::array();
  for (const auto& l : m.layers()) {
    json holes = json::array();
    for (const auto& h : l.holes()) holes.push_back(ring(h));
    layers.push_back({{"z", l.z()}, {"polygon", ring(l.outer())}, {"holes", holes}});
  }
  return {{"header", header(m.header())}, {"name", m.name().to_string()}, {"layers", layers}, {"width", m.width()}};
}

json to_json(const msg::FormationAssignment& m) {
  json slots = json::array();
  for (const auto& s : m.slots())
    slots.push_back({{"agent", s.agent()}, {"layer", s.layer()}, {"offset", vec(s.offset())}});
  return {{"header", header(m.header())},
          {"seq", m.seq()},
          {"last_event_id", m.last_event_id()},
          {"r0", m.r0()},
          {"r", m.r()},
          {"l_min", m.l_min()},
          {"l_s", m.l_s()},
          {"slots", slots}};
}

json to_json(const msg::MissionGoal& m) {
  return {{"header", header(m.header())}, {"position", vec(m.position())}, {"v_max", m.v_max()}, {"a_max", m.a_max()}};
}

}  // namespace dg::msgs
