#pragma once
// Receive-side validation (design.md §3): every sample is checked before anyone acts on it. Each
// function returns an empty string for a valid sample, else the reason it is rejected
// ("points[12].x is not finite"). Bounds are those of the IDL and the limits table
// (limits/limits.hpp): the numbers must be finite, sizes must match, ids, counts, speeds and
// positions must be within the limits, durations positive. A reader knows no mission box, so a
// position is checked against the coordinate limit (the largest world plus a margin); the scenario
// loader checks the mission's own box.
//
// The class of the reason, for counting refusals (metrics.json's dropped_samples), comes out through
// `why` when given.
#include <string>

#include "msgs/fwd.hpp"

namespace dg::msgs {

enum class Invalid { None, Malformed, NotFinite, BeyondLimit, BadId };
const char* name(Invalid why);  // "malformed", "not finite", "beyond a limit", "bad id"

std::string validate(const msg::Odometry& m, Invalid* why = nullptr);
std::string validate(const msg::PointCloud& m, Invalid* why = nullptr);
std::string validate(const msg::AgentTrajectory& m, Invalid* why = nullptr);
std::string validate(const msg::DvsTrajectory& m, Invalid* why = nullptr);
std::string validate(const msg::OccupancyMap& m, Invalid* why = nullptr);
std::string validate(const msg::SwarmEvent& m, Invalid* why = nullptr);
std::string validate(const msg::FormationShape& m, Invalid* why = nullptr);
std::string validate(const msg::FormationAssignment& m, Invalid* why = nullptr);
std::string validate(const msg::MissionGoal& m, Invalid* why = nullptr);

}  // namespace dg::msgs
