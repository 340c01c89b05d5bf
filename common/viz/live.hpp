#pragma once
// The swarm as dg-viz's live channels (report/foxglove.hpp), fed by the MissionMeter that dg-viz
// runs on what it hears (runner/intake.hpp), so the live view shows what dg-record measures:
//   /drones  every flying drone (as the meter says) where it is now, as often as drones() is called
//            (dg-viz: 20 Hz of wall time, so a mission at a time scale below 1 is not seen slower); a
//            drone gone is deleted
//   /paths   each drone's path over each finished mission second
//   /dvs     20 Hz; /safety 20 Hz, each message the worst of its five samples (max e_dist, min
//            distances), so no dip is lost between messages
//   /events  each event; /world once; /map each swarm map
// Times are mission seconds (0 at the first JOIN), as in run.mcap. drones() may run on a thread of
// its own, beside the meter's calls; the rest is the meter's thread's.
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "map/occupancy_map.hpp"
#include "report/foxglove.hpp"
#include "runner/meter.hpp"

namespace dg::viz {

// (channel index, t_ns, JSON message, origin wall ns or 0): Server::publish.
using Publish = std::function<void(std::size_t, std::uint64_t, std::string, std::int64_t)>;

class LiveChannels : public runner::MeterSink {
 public:
  LiveChannels(double agent_radius, Publish publish) : agent_radius_(agent_radius), publish_(std::move(publish)) {}

  void world(const report::World& w);
  void map(double t, const map::OccupancyMap& m);

  void state(double t, int agent, const Eigen::Vector3d& p, const Eigen::Vector3d& v) override;
  void dvs(double t, const formation::Dvs& dvs) override;
  void safety(double t, double e_dist, double min_agent_distance, double min_obstacle_clearance) override;
  void event(double t, const formation::SwarmEvent& event) override;
  void assignment(double, const formation::Assignment&) override {}

  // /drones at mission time t: of `states` (every drone heard, runner::SwarmIntake::states) those
  // flying. origin_wall_ns: when the newest odometry among them was received (latency statistics).
  void drones(double t, const std::map<int, runner::DroneState>& states, std::int64_t origin_wall_ns);

 private:
  struct Worst {
    double t = 0, e_dist = 0, agent = 0, obstacle = 0;
    int samples = 0;
  };

  double agent_radius_;
  Publish publish_;
  std::mutex drones_mutex_;                          // of the three below
  std::optional<double> frame_t_;                    // the meter's latest state time
  std::set<int> flying_;                             // the drones it gave then
  std::set<int> shown_;                              // in the last /drones
  std::map<int, std::vector<report::Vec3>> strips_;  // this second's path of each drone
  std::map<int, report::Vec3> last_point_;           // where each strip joins the one before
  long second_ = 0;
  Worst worst_;
};

}  // namespace dg::viz
