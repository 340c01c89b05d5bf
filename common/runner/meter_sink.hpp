#pragma once
// Where a MissionMeter passes on what it measured, as it measures: the run folder (Recording) or
// the live view of dg-viz (viz/live.hpp). The meter calls it in mission-time order: a safety row
// every sample, the flying drones' states and the DVS at 20 Hz, each assignment and event.
#include <Eigen/Core>

#include "formation/dvs.hpp"
#include "formation/paas.hpp"

namespace dg::runner {

class MeterSink {
 public:
  virtual ~MeterSink() = default;
  virtual void state(double t, int agent, const Eigen::Vector3d& p, const Eigen::Vector3d& v) = 0;
  virtual void dvs(double t, const formation::Dvs& dvs) = 0;
  // Non-finite distances: nothing to measure (one drone, no obstacle).
  virtual void safety(double t, double e_dist, double min_agent_distance, double min_obstacle_clearance) = 0;
  virtual void event(double t, const formation::SwarmEvent& event) = 0;
  virtual void assignment(double t, const formation::Assignment& assignment) = 0;
};

}  // namespace dg::runner
