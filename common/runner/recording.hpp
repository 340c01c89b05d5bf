#pragma once
// A run folder (dg-run --out DIR; dg-record writes the same): what flew, what was planned, what
// happened, for the report and for anyone with a spreadsheet. Plain files, one per stream:
//   states.csv        t,agent,x,y,z,vx,vy,vz           every flown state, 20 Hz
//   dvs.csv           t,x,y,z,r,alpha                   the DVS at mission time t, 20 Hz
//   safety.csv        t,e_dist,min_agent_distance,min_obstacle_clearance   per sample of the metrics
//   events.jsonl      {"t","id","kind","agents","positions"}   one line per applied event
//   assignments.jsonl {"t","seq","r","r0","l_s","slots":[{"agent","offset"}]}
//   world.json        {"bounds":{"min","max"},"boxes":[{"min","max"}],"cylinders":[{"center","radius","z"}],
//                      "goal","agent_radius"}   the obstacles as flown (gap walls and forests expanded)
//   map.jsonl         {"t","resolution","points":[[x,y,z]]}   one line per swarm map the recorder sees
//                      (2 Hz in dg-run): the centres of its occupied voxels, rounded to mm, so a
//                      replay shows what the guidance planned on, not only the obstacles as they are
//   params.yaml       the parameters flown (params/params.hpp): `dg-run --params` of it flies them again
//   metrics.json      the summary (design.md §7), written last: a folder without it is an unfinished run
// Times are mission seconds. Non-finite values are written as empty CSV fields / JSON null.
#include <Eigen/Core>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "params/params.hpp"
#include "formation/paas.hpp"
#include "map/occupancy_map.hpp"
#include "metrics/metrics.hpp"
#include "runner/meter_sink.hpp"
#include "sim/world.hpp"

namespace dg::runner {

// world.json: the obstacles as flown, the mission box, the goal and r_a.
nlohmann::json world_json(const sim::World& world, const Eigen::Vector3d& goal, double agent_radius);

class Recording : public MeterSink {
 public:
  // Creates `dir` (and parents). Throws std::runtime_error naming the path when it cannot.
  explicit Recording(const std::string& dir);

  // What the report draws and measures against; written at once, whole.
  void world(const sim::World& world, const Eigen::Vector3d& goal, double agent_radius);
  void params(const params::Params& params);  // written at once, whole
  void state(double t, int agent, const Eigen::Vector3d& p, const Eigen::Vector3d& v) override;
  void dvs(double t, const formation::Dvs& dvs) override;
  void safety(double t, double e_dist, double min_agent_distance, double min_obstacle_clearance) override;
  void event(double t, const formation::SwarmEvent& event) override;
  void assignment(double t, const formation::Assignment& assignment) override;
  void map(double t, const map::OccupancyMap& m);
  void summary(const metrics::Summary& summary);  // flushes every stream

  const std::string& dir() const { return dir_; }

 private:
  std::ofstream open(const std::string& name, const char* header);

  std::string dir_;
  std::ofstream states_, dvs_, safety_, events_, assignments_, map_;
};

}  // namespace dg::runner
