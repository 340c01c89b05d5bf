#pragma once
// The measurements of design.md §7 over one mission, whatever flies it: the in-process runner feeds
// its simulated states, dg-record the odometry it hears over DDS. Either way the same summary comes
// out (the JSON of dg-run), and with a Recording the same run folder (or with dg-viz's sink, a live view).
//
// Feed, in time order: the assignments and the events as they happen, and a sample every 10 ms
// (metrics::kMaxSamplePeriod) with every flying drone's state and the DVS at that time.
//
// A recovery is measured against the assignment made after its event: until that arrives (over
// DDS, dg-record hears the event before dg-paas's answer) the old one would call the swarm formed
// at once — without the joiners, or without the drones that left.
#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <set>

#include "formation/dvs.hpp"
#include "formation/paas.hpp"
#include "metrics/metrics.hpp"
#include "runner/meter_sink.hpp"
#include "sim/world.hpp"

namespace dg::runner {

struct DroneState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
};

// A drone's state as heard, and when it was sampled (mission ns).
struct StampedState {
  std::int64_t stamp_ns = 0;
  DroneState state;
};
// Every drone where it was at t_ns: each state carried along its velocity from its stamp, over at
// most max_s (beyond that, held). Over DDS the latest samples of two drones can be ticks apart —
// each drone's odometry has a writer of its own, and a late sampler catches up in bursts — and a
// pair flying side by side at 2 m/s showed 0.27 m closer than it was. Over 0.1 s at the
// acceleration limit (7 m/s^2) the carried position is within 4 cm.
std::map<int, DroneState> states_at(const std::map<int, StampedState>& heard, std::int64_t t_ns, double max_s = 0.1);

class MissionMeter {
 public:
  // sink may be null; it must outlive the meter.
  MissionMeter(sim::World world, double r_agent, Eigen::Vector3d goal, MeterSink* sink = nullptr);

  void assignment(double t, const formation::Assignment& assignment);
  // starts_recovery: false for the mission's start JOIN, which is no join into a formation. Every
  // event heard is told, and judged by PAAS's own rule (formation::Membership): one PAAS refuses or
  // that changes nothing is listed as refused and needs no recovery. The events say who is measured: a JOIN adds its
  // drones, a LEAVE on command takes them out, and a LEAVE dg-paas inferred from a planner's silence
  // (formation::inferred_leave) takes them out of the formation only: their vehicles fly on, and a collision with one
  // is a collision (dg-record stopped watching such a drone until its JOIN back).
  void event(double t, const formation::SwarmEvent& event, bool starts_recovery = true);
  // drones: every drone's state that is known; those not flying (see event) are not measured. dvs:
  // the DVS at t, if there is one. Returns e_dist against the assignment.
  double sample(double t, const std::map<int, DroneState>& drones, const std::optional<formation::Dvs>& dvs);

  double e_dist() const { return e_dist_; }
  // Where a mission may end before its time limit, in process and (through dg-record's done.json)
  // between processes alike: at least `events` events told, the start JOIN included, each
  // recovered, and the swarm formed at the goal.
  bool done(std::size_t events) const;

  // success, collisions, clearances, t_f, recoveries, e_dist_final, scale; compute and times are the
  // caller's.
  metrics::Summary summary(double time_limit) const;

 private:
  metrics::MetricsRecorder recorder_;
  metrics::FlightTimer flight_;
  metrics::RecoveryTimer recovery_;
  std::optional<formation::Assignment> assignment_;
  std::vector<metrics::ScaleSample> scale_;
  MeterSink* sink_;
  Eigen::Vector3d goal_;
  double e_dist_ = 0.0;
  // The offsets e_dist was last scored against and their diameter L: the same while the assignment is.
  std::vector<Eigen::Vector3d> scored_offsets_;
  double scored_diameter_ = 0.0;
  bool at_goal_ = false;
  bool dvs_flew_ = false;             // a DVS was sampled: recoveries then wait for its scale
  bool awaiting_assignment_ = false;  // an event happened, its assignment has not come yet
  long samples_ = 0;
  std::size_t events_ = 0;         // told through event()
  formation::Membership members_;  // of the formation, by PAAS's rule: a recovery's counts
  std::vector<metrics::RefusedEvent> refused_;
  std::set<int> flying_;  // measured
};

}  // namespace dg::runner
