#pragma once
// The agents on the formation's outline (paper II-C): the ones whose slots lie on the convex hull
// of the slot offsets in xy. They see the environment first, so only they forward their LiDAR
// clouds to dg-mapper.
#include <set>

#include "formation/paas.hpp"

namespace dg::formation {

// Agent ids of the assigned slots on the xy convex hull (collinear hull points included). With
// three or fewer slots every assigned agent is on the outline.
std::set<int> outline_agents(const Formation& formation);

}  // namespace dg::formation
