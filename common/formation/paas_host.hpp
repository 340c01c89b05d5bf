#pragma once
// The rules of dg-paas around the Paas step, transport-free, so that dg-paas and the in-process
// runner apply the same ones: inputs in arrival order (events, shapes), a drone's planner taken as
// gone when its liveliness lapses or it has been silent too long, and a new assignment after any
// change, with the slots placed where the flying DVS is.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "formation/dvs.hpp"
#include "formation/paas.hpp"
#include "traj/trajectory.hpp"

namespace dg::formation {

class PaasHost {
 public:
  // No shape: events wait for the first one (set_shape), and are dropped with a warning until then.
  // silent_s: see silent().
  PaasHost(std::optional<Shape> shape, FormationParams params, double silent_s);

  // Returns whether it was applied and changed the agent set.
  bool on_event(const SwarmEvent& event);
  void on_shape(Shape shape, double width);
  void on_trajectory(int id, traj::Trajectory plan, std::int64_t now_ns);
  void on_lost(int id);  // the drone's plan writer lost its liveliness
  void on_dvs(traj::Trajectory dvs);

  // Current members whose planner is gone: its liveliness lapsed, or no plan came for silent_s
  // (mission s). Each is returned once, for the caller to announce its LEAVE (kReasonPlannerLost).
  // [decision] Both signals: under dg-launch a killed host's writers were reported only when its
  // participant's lease ended (3 s on `local`), not at their 1 s liveliness lease (Fast DDS 2.9
  // keeps one liveliness state per participant for several readers and writers: eProsima/Fast-DDS
  // #4373, #4610). The price: a host starved of CPU for silent_s is taken as gone.
  std::vector<int> silent(std::int64_t now_ns);

  // A new assignment when an input changed the agent set or the shape since the last one, the
  // slots placed on the DVS where it is at now_ns, or on the swarm before there is one. A failure is
  // logged and leaves the last assignment in force.
  const Assignment* step(std::int64_t now_ns);

  const std::optional<Paas>& paas() const { return paas_; }

 private:
  std::optional<Paas> paas_;
  FormationParams params_;
  double silent_s_;
  bool changed_ = false;
  std::map<int, traj::Trajectory> plans_;  // every drone's latest
  std::map<int, std::int64_t> heard_ns_;
  std::set<int> lost_;
  std::optional<traj::Trajectory> dvs_;
};

}  // namespace dg::formation
