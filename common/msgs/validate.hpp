#pragma once
// Receive-side validation (design.md §3): every sample is checked before anyone acts on it. Each
// function returns an empty string for a valid sample, else the reason it is rejected
// ("points[12].x is not finite"). Bounds are those of the IDL; the numbers must be finite, sizes
// must match, ids must be in range, durations positive.
#include <string>

#include "msgs/fwd.hpp"

namespace dg::msgs {

std::string validate(const msg::Odometry& m);
std::string validate(const msg::PointCloud& m);
std::string validate(const msg::AgentTrajectory& m);
std::string validate(const msg::DvsTrajectory& m);
std::string validate(const msg::OccupancyMap& m);
std::string validate(const msg::SwarmEvent& m);
std::string validate(const msg::FormationShape& m);
std::string validate(const msg::FormationAssignment& m);
std::string validate(const msg::MissionGoal& m);

}  // namespace dg::msgs
