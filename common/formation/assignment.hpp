#pragma once
// Exact linear assignment (paper III-A, "Formation Assignment"): shortest augmenting paths with
// dual potentials (the Jonker–Volgenant augmentation step, Dijkstra on reduced costs), warm-started
// by an ε-scaling auction; dense costs, O(n³) worst case, about 50 ms for 1000 × 1000 geometric
// costs. Exactly optimal, not greedy; deterministic (fixed orders, ties to the lower index).
#include <Eigen/Core>

#include <vector>

namespace dg::formation {

using CostMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Minimum total cost matching of rows to columns. Rectangular costs are fine: with rows ≤ cols every
// row gets a distinct column, otherwise every column gets a distinct row and the rest get -1.
// Returns the column of each row. Throws FormationError on a non-finite cost.
std::vector<int> solve_assignment(const CostMatrix& cost);

}  // namespace dg::formation
