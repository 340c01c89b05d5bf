#pragma once
// Independent references for the formation tests: brute-force assignment, an optimality certificate
// (no improving cyclic exchange) and a winding-number point-in-polygon.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "formation/assignment.hpp"
#include "formation/geometry.hpp"

namespace dg::formation::test {

inline double matching_cost(const CostMatrix& c, const std::vector<int>& col_of_row) {
  double total = 0;
  for (Eigen::Index i = 0; i < c.rows(); ++i)
    if (col_of_row[i] >= 0) total += c(i, col_of_row[i]);
  return total;
}

// Minimum over all matchings that use min(rows, cols) pairs, by exhaustive search.
inline double brute_force_cost(const CostMatrix& c) {
  if (c.rows() > c.cols()) return brute_force_cost(c.transpose());
  std::vector<char> used(c.cols(), 0);
  double best = std::numeric_limits<double>::infinity();
  auto search = [&](auto&& self, Eigen::Index row, double sum) -> void {
    if (row == c.rows()) {
      best = std::min(best, sum);
      return;
    }
    for (Eigen::Index j = 0; j < c.cols(); ++j)
      if (!used[j]) used[j] = 1, self(self, row + 1, sum + c(row, j)), used[j] = 0;
  };
  search(search, 0, 0.0);
  return best;
}

// A perfect matching of a square problem is optimal iff no cyclic exchange of columns among its
// rows lowers the cost: Bellman–Ford finds no negative cycle in the exchange graph.
inline bool no_improving_cycle(const CostMatrix& c, const std::vector<int>& col_of_row) {
  const Eigen::Index n = c.rows();
  const double eps = 1e-9 * std::max(1.0, c.cwiseAbs().maxCoeff());
  std::vector<double> dist(n, 0.0);
  for (Eigen::Index pass = 0; pass <= n; ++pass) {
    bool relaxed = false;
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index k = 0; k < n; ++k) {  // row i takes row k's column
        const double w = c(i, col_of_row[k]) - c(i, col_of_row[i]);
        if (dist[i] + w < dist[k] - eps) dist[k] = dist[i] + w, relaxed = true;
      }
    if (!relaxed) return true;
  }
  return false;
}

inline bool winding_inside(const Ring& ring, const Eigen::Vector2d& p) {
  double turn = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Eigen::Vector2d a = ring[i] - p, b = ring[(i + 1) % ring.size()] - p;
    turn += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return std::abs(turn) > M_PI;
}

inline bool inside_region(const Region& r, const Eigen::Vector2d& p) {
  if (!winding_inside(r.outer, p)) return false;
  for (const Ring& hole : r.holes)
    if (winding_inside(hole, p)) return false;
  return true;
}

}  // namespace dg::formation::test
