#pragma once
// Between messages (idl/) and the algorithm types of common/: the only place that knows both, so
// the algorithms never see a generated type and the services never repack by hand.
// Every from-message function expects a sample that passed msgs::validate.
#include "formation/paas.hpp"
#include "map/cloud.hpp"
#include "map/occupancy_map.hpp"
#include "msgs/fwd.hpp"
#include "traj/trajectory.hpp"

namespace dg::msgs {

msg::Vec3 to_vec3(const Eigen::Vector3d& v);
Eigen::Vector3d from_vec3(const msg::Vec3& v);

// Agent trajectories are 3-D, DVS trajectories 5-D (p_W, r, alpha); the layouts are the IDL's.
// to_msg throws std::invalid_argument on a dimension mismatch or more than MAX_TRAJ_PIECES pieces.
traj::Trajectory from_msg(const msg::AgentTrajectory& m);
traj::Trajectory from_msg(const msg::DvsTrajectory& m);
void to_msg(const traj::Trajectory& t, int agent, msg::AgentTrajectory& m);
void to_msg(const traj::Trajectory& t, std::uint64_t assignment_seq, msg::DvsTrajectory& m);

// Throws formation::FormationError if the polygons are not a valid shape.
formation::Shape from_msg(const msg::FormationShape& m);
void to_msg(const formation::Shape& s, msg::FormationShape& m);

// The slots with an agent; layers, energy and shape_xy are not on the wire and come back empty.
formation::Assignment from_msg(const msg::FormationAssignment& m);
void to_msg(const formation::Assignment& a, msg::FormationAssignment& m);

formation::SwarmEvent from_msg(const msg::SwarmEvent& m);
void to_msg(const formation::SwarmEvent& e, msg::SwarmEvent& m);

// Point clouds (dg/agent/scan, dg/swarm/cloud): sensor origin and world-frame points.
map::Cloud from_msg(const msg::PointCloud& m);
void to_msg(int agent, const map::Cloud& c, msg::PointCloud& m);  // throws if more than MAX_CLOUD_POINTS

// The swarm map (dg/map/occupancy), decoded within its bounds; throws map::MapDecodeError.
map::OccupancyMap from_msg(const msg::OccupancyMap& m);

}  // namespace dg::msgs
