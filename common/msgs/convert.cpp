#include "msgs/convert.hpp"

#include <stdexcept>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "FormationShape.h"
#include "OccupancyMap.h"
#include "PointCloud.h"
#include "SwarmEvent.h"

namespace dg::msgs {

namespace {

// Messages store piece-major, then power, then dimension: row-major (6M x D), which is exactly a
// row-major map of the trajectory's coefficient matrix.
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

traj::Trajectory trajectory(std::int64_t start_ns, const std::vector<double>& durations,
                            const std::vector<double>& coeffs, int dims) {
  const auto m = static_cast<Eigen::Index>(durations.size());
  Eigen::VectorXd T = Eigen::Map<const Eigen::VectorXd>(durations.data(), m);
  Eigen::MatrixXd c = Eigen::Map<const RowMajor>(coeffs.data(), traj::kCoeffs * m, dims);
  return traj::Trajectory(start_ns, std::move(T), std::move(c));
}

void pack(const traj::Trajectory& t, int dims, std::int64_t& start_ns, std::vector<double>& durations,
          std::vector<double>& coeffs) {
  if (t.dim() != dims)
    throw std::invalid_argument("trajectory has " + std::to_string(t.dim()) + " dimensions, message needs " +
                                std::to_string(dims));
  if (t.pieces() < 1 || t.pieces() > msg::MAX_TRAJ_PIECES)
    throw std::invalid_argument("trajectory has " + std::to_string(t.pieces()) + " pieces, message takes 1 to " +
                                std::to_string(msg::MAX_TRAJ_PIECES));
  start_ns = t.t0_ns();
  durations.assign(t.durations().data(), t.durations().data() + t.pieces());
  coeffs.resize(static_cast<std::size_t>(t.coeffs().size()));
  Eigen::Map<RowMajor>(coeffs.data(), t.coeffs().rows(), dims) = t.coeffs();
}

formation::Ring ring(const msg::Ring& r) {
  formation::Ring out;
  for (const auto& p : r.points()) out.emplace_back(p.x(), p.y());
  return out;
}
msg::Ring ring(const formation::Ring& r) {
  msg::Ring out;
  for (const auto& p : r) {
    msg::Vec2 v;
    v.x(p.x());
    v.y(p.y());
    out.points().push_back(v);
  }
  return out;
}

}  // namespace

msg::Vec3 to_vec3(const Eigen::Vector3d& v) {
  msg::Vec3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}
Eigen::Vector3d from_vec3(const msg::Vec3& v) { return {v.x(), v.y(), v.z()}; }

traj::Trajectory from_msg(const msg::AgentTrajectory& m) {
  return trajectory(m.start_ns(), m.durations(), m.coeffs(), 3);
}
traj::Trajectory from_msg(const msg::DvsTrajectory& m) {
  return trajectory(m.start_ns(), m.durations(), m.coeffs(), formation::Dvs::kDim);
}

void to_msg(const traj::Trajectory& t, int agent, msg::AgentTrajectory& m) {
  m.agent(agent);
  pack(t, 3, m.start_ns(), m.durations(), m.coeffs());
}
void to_msg(const traj::Trajectory& t, std::uint64_t assignment_seq, msg::DvsTrajectory& m) {
  m.assignment_seq(assignment_seq);
  pack(t, formation::Dvs::kDim, m.start_ns(), m.durations(), m.coeffs());
}

formation::Shape from_msg(const msg::FormationShape& m) {
  std::vector<formation::ShapeLayer> layers;
  for (const auto& l : m.layers()) {
    formation::ShapeLayer layer{l.z(), {ring(l.outer()), {}}};
    for (const auto& h : l.holes()) layer.region.holes.push_back(ring(h));
    layers.push_back(std::move(layer));
  }
  return formation::Shape(m.name().to_string(), std::move(layers));
}

void to_msg(const formation::Shape& s, msg::FormationShape& m) {
  m.name(s.name());
  m.layers().clear();
  for (const auto& l : s.layers()) {
    msg::ShapeLayer layer;
    layer.z(l.z);
    layer.outer(ring(l.region.outer));
    for (const auto& h : l.region.holes) layer.holes().push_back(ring(h));
    m.layers().push_back(std::move(layer));
  }
}

formation::Assignment from_msg(const msg::FormationAssignment& m) {
  formation::Assignment a;
  a.seq = m.seq();
  a.last_event_id = m.last_event_id();
  a.r0 = m.r0();
  a.r = m.r();
  a.l_min = m.l_min();
  a.l_s = m.l_s();
  for (const auto& s : m.slots())
    a.slots.push_back({s.agent(), s.layer(), from_vec3(s.offset()), Eigen::Vector2d::Zero()});
  return a;
}

void to_msg(const formation::Assignment& a, msg::FormationAssignment& m) {
  m.seq(a.seq);
  m.last_event_id(a.last_event_id);
  m.r0(a.r0);
  m.r(a.r);
  m.l_min(a.l_min);
  m.l_s(a.l_s);
  m.slots().clear();
  for (const auto& s : a.slots) {
    if (s.agent < 0) continue;  // more slots than agents: the empty ones are not flown
    msg::Slot slot;
    slot.agent(s.agent);
    slot.layer(s.layer);
    slot.offset(to_vec3(s.offset));
    m.slots().push_back(slot);
  }
}

formation::SwarmEvent from_msg(const msg::SwarmEvent& m) {
  formation::SwarmEvent e;
  e.id = m.event_id();
  e.kind = m.kind() == msg::JOIN ? formation::SwarmEvent::Kind::Join : formation::SwarmEvent::Kind::Leave;
  e.agents = m.agents();
  for (const auto& p : m.positions()) e.positions.push_back(from_vec3(p));
  e.reason = m.reason().to_string();
  return e;
}

void to_msg(const formation::SwarmEvent& e, msg::SwarmEvent& m) {
  m.event_id(e.id);
  m.kind(e.kind == formation::SwarmEvent::Kind::Join ? msg::JOIN : msg::LEAVE);
  m.agents(e.agents);
  m.positions().clear();
  for (const auto& p : e.positions) m.positions().push_back(to_vec3(p));
  m.reason(e.reason);
}

map::Cloud from_msg(const msg::PointCloud& m) {
  map::Cloud c{from_vec3(m.origin()), {}};
  c.points.reserve(m.points().size());
  for (const auto& p : m.points()) c.points.emplace_back(p.x(), p.y(), p.z());
  return c;
}

void to_msg(int agent, const map::Cloud& c, msg::PointCloud& m) {
  if (c.points.size() > static_cast<std::size_t>(msg::MAX_CLOUD_POINTS))
    throw std::invalid_argument(std::to_string(c.points.size()) + " points do not fit one cloud message");
  m.agent(agent);
  m.origin(to_vec3(c.origin));
  m.points().resize(c.points.size());
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    m.points()[i].x(c.points[i].x());
    m.points()[i].y(c.points[i].y());
    m.points()[i].z(c.points[i].z());
  }
}

map::OccupancyMap from_msg(const msg::OccupancyMap& m) {
  return map::OccupancyMap::decode(m.octree(), Eigen::AlignedBox3d(from_vec3(m.min()), from_vec3(m.max())),
                                   m.resolution());
}

}  // namespace dg::msgs
