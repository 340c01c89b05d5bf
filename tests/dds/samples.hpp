#pragma once
// One valid, non-trivial sample of every message type, varied by `k` so tests can tell samples apart.
#include <cmath>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "FormationShape.h"
#include "MissionGoal.h"
#include "OccupancyMap.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "SwarmEvent.h"

namespace dg::test {

inline msg::Vec3 v3(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

inline void stamp(msg::Header& h, int k) {
  h.sender(msg::SENDER_TEST);
  h.seq(static_cast<unsigned long long>(k) + 1);
  h.stamp_ns(1000000000LL * k + 17);
}

inline msg::Odometry odometry(int k = 0) {
  msg::Odometry m;
  stamp(m.header(), k);
  m.agent(3 + k);
  m.position(v3(1.5 + k, -2.0, 1.25));
  m.velocity(v3(0.5, 0.25, 0));
  m.acceleration(v3(0, 0, -0.125));
  m.yaw(0.3);
  return m;
}

inline msg::PointCloud cloud(int k = 0, int n = 500) {
  msg::PointCloud m;
  stamp(m.header(), k);
  m.agent(2);
  m.origin(v3(k, 0, 1.5));
  for (int i = 0; i < n; ++i) {
    msg::Vec3f p;
    p.x(std::cos(0.01f * i) * 5.0f);
    p.y(std::sin(0.01f * i) * 5.0f);
    p.z(0.001f * i + k);
    m.points().push_back(p);
  }
  return m;
}

inline msg::AgentTrajectory agent_trajectory(int k = 0, int pieces = 4) {
  msg::AgentTrajectory m;
  stamp(m.header(), k);
  m.agent(5);
  m.start_ns(2000000000LL + k);
  for (int i = 0; i < pieces; ++i) m.durations().push_back(0.5 + 0.1 * i);
  for (int i = 0; i < 18 * pieces; ++i) m.coeffs().push_back(0.01 * i - k);
  return m;
}

inline msg::DvsTrajectory dvs_trajectory(int k = 0, int pieces = 3) {
  msg::DvsTrajectory m;
  stamp(m.header(), k);
  m.assignment_seq(4 + k);
  m.start_ns(3000000000LL + k);
  for (int i = 0; i < pieces; ++i) m.durations().push_back(1.0 + 0.25 * i);
  for (int i = 0; i < 30 * pieces; ++i) m.coeffs().push_back(0.02 * i + k);
  return m;
}

inline msg::OccupancyMap occupancy_map(int k = 0) {
  msg::OccupancyMap m;
  stamp(m.header(), k);
  m.min(v3(-20, -10, 0));
  m.max(v3(20, 10, 4));
  m.resolution(0.2);
  m.insertions(10 + k);
  for (int i = 0; i < 3000; ++i) m.octree().push_back(static_cast<uint8_t>((i * 7 + k) & 0xFF));
  return m;
}

inline msg::SwarmEvent join_event(int k = 0) {
  msg::SwarmEvent m;
  stamp(m.header(), k);
  m.event_id(1000 + k);
  m.kind(msg::JOIN);
  m.agents({20 + k % 1000, 21 + k % 1000});
  m.positions({v3(1, 2, 1.5), v3(-1, 2, 1.5)});
  m.reason("test");
  return m;
}

inline msg::Ring ring(double r, int n) {
  msg::Ring ring;
  for (int i = 0; i < n; ++i) {
    msg::Vec2 p;
    p.x(r * std::cos(2 * M_PI * i / n));
    p.y(r * std::sin(2 * M_PI * i / n));
    ring.points().push_back(p);
  }
  return ring;
}

inline msg::FormationShape shape(int k = 0) {
  msg::FormationShape m;
  stamp(m.header(), k);
  m.name("hexagon-with-hole");
  msg::ShapeLayer layer;
  layer.z(0.0);
  layer.outer(ring(1.0 + k, 6));
  layer.holes().push_back(ring(0.3, 4));
  m.layers().push_back(layer);
  return m;
}

inline msg::FormationAssignment assignment(int k = 0, int n = 7) {
  msg::FormationAssignment m;
  stamp(m.header(), k);
  m.seq(1 + k);
  m.last_event_id(99);
  m.r0(1.0);
  m.r(1.2);
  m.l_min(0.5);
  m.l_s(0.6);
  for (int i = 0; i < n; ++i) {
    msg::Slot s;
    s.agent(i);
    s.layer(0);
    s.offset(v3(std::cos(i), std::sin(i), 0));
    m.slots().push_back(s);
  }
  return m;
}

inline msg::MissionGoal goal(int k = 0) {
  msg::MissionGoal m;
  stamp(m.header(), k);
  m.position(v3(7 + k, 0, 1.5));
  m.v_max(2.0);
  m.a_max(7.0);
  return m;
}

}  // namespace dg::test
