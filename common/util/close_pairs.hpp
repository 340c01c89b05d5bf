#pragma once
// Close pairs of a point set without visiting all n^2 / 2 pairs: a sweep along the axis of widest
// spread that stops comparing a point once the next one along that axis is farther than what is
// still sought. For a swarm or a formation spread in the plane that is O(n log n); only points piled
// up along one line perpendicular to the swept axis would bring back n^2.
#include <Eigen/Core>

#include <utility>
#include <vector>

namespace dg::util {

// The smallest distance between two columns of `points` (+inf for fewer than two). With `near`,
// also every pair (i < j, column indices) closer than `reach`, in no particular order.
double closest_pair(const Eigen::Matrix3Xd& points, double reach = 0.0,
                    std::vector<std::pair<int, int>>* near = nullptr);

}  // namespace dg::util
