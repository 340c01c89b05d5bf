#pragma once
// A* over the cells of a distance field: the global front end of the SF baseline (Quan et al.,
// ICRA 2022, who take it from EGO-Swarm), which searches the swarm map for a path of the
// formation's centre to the goal.
//
// A cell is passable when its centre value is >= clearance, i.e. the map inflated by the clearance
// (the caller's agent radius plus margins). Moves go to the 26 neighbours at their Euclidean length;
// the heuristic is the straight distance to the goal, so the path is the shortest on the lattice.
// [decision] A start inside the inflated space (a drone brushing a wall) is not a failure: from a
// cell below the clearance a move may go to any neighbour of a larger value, so the path climbs out
// along the field and never crosses an obstacle on the way (through a wall the value falls first).
// Unknown space is free in the field (OccupancyMap), so the path may run through it, as in EGO-Swarm.
#include <Eigen/Core>

#include <optional>
#include <vector>

#include "map/distance_field.hpp"

namespace dg::map {

// The path from start to goal: start, the centres of the cells where the lattice path turns, goal.
// Empty when no path exists (the goal's cell is not passable or not reachable). Throws
// std::invalid_argument when start or goal is not finite or lies outside the field's grid, or when
// clearance is not finite.
std::optional<std::vector<Eigen::Vector3d>> find_path(const DistanceField& field, const Eigen::Vector3d& start,
                                                      const Eigen::Vector3d& goal, double clearance);

}  // namespace dg::map
