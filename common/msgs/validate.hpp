#pragma once
// Receive-side validation (design.md §3): every sample is checked before anyone acts on it. Each
// function returns an empty string for a valid sample, else the reason it is rejected
// ("points[12].x is not finite"). Bounds are those of the IDL and the limits table
// (limits/limits.hpp): the numbers must be finite, sizes must match, ids, counts, speeds and
// positions must be within the limits, durations positive. A reader knows no mission box, so a
// position is checked against the coordinate limit (the largest world plus a margin); the scenario
// loader checks the mission's own box.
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
