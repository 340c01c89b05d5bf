#pragma once
// A mission heard over DDS, measured in mission time (dg-record, dg-viz): the DDS threads hand over
// what they hear, and advance() feeds the MissionMeter a sample every 10 ms of mission time from the
// latest state of each drone, held between messages, each after the events and assignments heard
// before it. Mission time 0 is the first JOIN heard (dg-ctl start plays the scenario's start first).
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "formation/paas.hpp"
#include "runner/meter.hpp"
#include "traj/trajectory.hpp"

namespace dg::runner {

class SwarmIntake {
 public:
  // meter must outlive the intake.
  explicit SwarmIntake(MissionMeter& meter) : meter_(meter) {}

  // Thread-safe. A drone's state as heard (mission ns). truth: dg-sim's true state, which replaces
  // the odometry of the drones it emulates, since a planner's estimate is off by the localisation
  // error; a real drone has only its odometry to go by.
  void state(int agent, const StampedState& s, bool truth);
  void dvs(traj::Trajectory dvs);
  void assignment(std::int64_t now_ns, formation::Assignment a);
  void event(std::int64_t now_ns, formation::SwarmEvent e);

  // Feeds the meter every sample due up to now_ns, and after each calls after_sample(t); stops
  // early when the process is told to stop (a starved machine's backlog still ends). Returns the
  // mission time of the last sample, nullopt before the first JOIN.
  std::optional<double> advance(std::int64_t now_ns, const std::function<void(double t)>& after_sample = {});
  // Every drone heard, where it is at now_ns (carried along its velocity, runner::states_at).
  std::map<int, DroneState> states(std::int64_t now_ns) const;
  // Mission seconds of a time on the mission clock; nullopt before the first JOIN.
  std::optional<double> mission_time(std::int64_t ns) const;
  // Samples fed so far (10 ms each).
  std::int64_t samples() const;
  // The drones that joined at least window_s before now_ns (and did not leave on command) and have
  // never been heard: a listener cut off from their vehicles (a secured key exchange that never
  // completed, docs/security.md).
  std::vector<int> unheard(std::int64_t now_ns, double window_s) const;

 private:
  MissionMeter& meter_;
  mutable std::mutex mutex_;
  std::optional<std::int64_t> t0_ns_;
  std::map<int, StampedState> drones_;  // every drone heard; the meter picks who is flying
  std::map<int, std::int64_t> joined_;  // the drones joined and not left on command, and since when
  std::set<int> true_state_;
  std::optional<traj::Trajectory> dvs_;
  std::vector<std::pair<std::int64_t, formation::Assignment>> assignments_;
  std::vector<std::pair<std::int64_t, formation::SwarmEvent>> events_;
  std::int64_t tick_ = 0;  // samples since t0
  bool first_event_ = true;
};

}  // namespace dg::runner
