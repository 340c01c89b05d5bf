#pragma once
// Messages as JSON, for people and scripts: `dg-ctl echo TOPIC` prints one line per sample, and the
// run recorder writes these. Field names are the IDL's; times stay int64 ns.
#include <nlohmann/json_fwd.hpp>

#include "msgs/fwd.hpp"

namespace dg::msgs {

nlohmann::json to_json(const msg::Odometry& m);
nlohmann::json to_json(const msg::PointCloud& m);
nlohmann::json to_json(const msg::AgentTrajectory& m);
nlohmann::json to_json(const msg::DvsTrajectory& m);
nlohmann::json to_json(const msg::OccupancyMap& m);  // octree as its byte count, not its bytes
nlohmann::json to_json(const msg::SwarmEvent& m);
nlohmann::json to_json(const msg::FormationShape& m);
nlohmann::json to_json(const msg::FormationAssignment& m);
nlohmann::json to_json(const msg::MissionGoal& m);

}  // namespace dg::msgs
