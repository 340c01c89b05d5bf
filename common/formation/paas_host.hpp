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

// When dg-paas takes a member's planner as gone (PaasHost::liveness), in mission s.
struct Liveness {
  double silent_s;   // no plan for this long, while the others' plans came
  double unheard_s;  // no plan at all this long after its JOIN
  double admit_s;    // the assignment waits this long for a joiner's first plan (PaasHost::step)
};

class PaasHost {
 public:
  // No shape: events wait for the first one (on_shape), up to limits::kMaxEvents of them; the shape
  // and the start JOIN can arrive in either order.
  PaasHost(std::optional<Shape> shape, FormationParams params, Liveness liveness);

  // Returns whether it was applied and changed the agent set.
  bool on_event(const SwarmEvent& event);
  // Returns whether the shape was taken. One that cannot be formed (more layers than the drones
  // heard, or a bad width) is refused, logged with why, and the shape in force stays.
  bool on_shape(Shape shape, double width);
  void on_trajectory(int id, traj::Trajectory plan);  // an older one than the latest is dropped
  void on_lost(int id);                               // the drone's plan writer lost its liveliness
  // Evidence that drone `id` exists: its first plan (on_trajectory), or in process the vehicle the
  // runner made for its JOIN. Only such a drone gets a slot (step).
  void on_heard(int id);
  void on_dvs(traj::Trajectory dvs);

  // The events the drones' own evidence calls for, for the caller to number (SwarmEvent::id) and
  // announce, each once:
  // - the LEAVE (kReasonPlannerLost) of a member whose plan writer lost its liveliness (and this
  //   host has been awake silent_s / 2 since it heard it: a lease also runs out in a stall of this
  //   host, which took a healthy drone as gone in 1 of 30 soak runs), or which is
  //   silent: its latest plan starts silent_s before the newest plan of any drone (the senders'
  //   clock), and this host has been awake silent_s since it last heard it; or of a joiner that
  //   sent no plan in the unheard_s this host was awake since its JOIN (kReasonNeverHeard). A host that stalls
  //   does not take the healthy for gone: the plans queued meanwhile are as current as ever, a stall
  //   counts as awake for at most kMaxAwakeStep, and the caller reads its queue before it asks.
  // - the JOIN (kReasonPlannerBack) of a drone so taken as gone that is heard again: a plan newer
  //   than its last before, placed where that plan is at now_ns.
  // [decision] Both signals for a LEAVE: under dg-launch a killed host's writers were reported only
  // when its participant's lease ended (3 s on `local`), not at their 1 s liveliness lease (Fast DDS
  // 2.9 keeps one liveliness state per participant for several readers and writers: eProsima/Fast-DDS
  // #4373, #4610). The price: a host starved of CPU for silent_s leaves, and joins again once it
  // plans.
  std::vector<SwarmEvent> liveness(std::int64_t now_ns);
  static constexpr std::int64_t kMaxAwakeStep = 100'000'000;  // ns: five of dg-paas's loops

  // A new assignment when an input changed the agent set or the shape since the last one, the
  // slots placed on the DVS where it is at now_ns, or on the swarm before there is one. A failure is
  // logged and leaves the last assignment in force.
  // A joiner gets a slot once it is heard (on_heard): the assignment waits up to admit_s after a
  // JOIN for the joiners' first plans, then goes out without those still unheard, who get theirs
  // when they are heard. A JOIN of drones that do not exist so never scales the formation for them (500
  // such joiners once sent the four drones of a mission out of its box).
  const Assignment* step(std::int64_t now_ns);
  bool due() const { return changed_; }  // step() has an assignment to make, now or once joiners are heard

  const std::optional<Paas>& paas() const { return paas_; }

 private:
  std::optional<Paas> paas_;
  std::vector<SwarmEvent> held_;  // events before the first shape
  FormationParams params_;
  Liveness liveness_;
  bool changed_ = false;
  std::map<int, traj::Trajectory> plans_;        // every drone's latest
  std::set<int> present_;                        // on_heard
  std::map<int, std::int64_t> heard_awake_ns_;   // awake_ns_ when it was last heard
  std::set<int> lost_;                           // liveliness lost, not yet judged
  std::map<int, std::int64_t> joined_awake_ns_;  // awake_ns_ at its JOIN
  std::map<int, std::int64_t> gone_t0_ns_;       // taken as gone: the start of its last plan
  std::optional<std::int64_t> last_now_ns_;
  std::int64_t awake_ns_ = 0;
  std::optional<traj::Trajectory> dvs_;
};

}  // namespace dg::formation
