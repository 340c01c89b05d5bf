#include "formation/assignment.hpp"

#include "formation/geometry.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <utility>

namespace dg::formation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Square problem with dual potentials u (rows) and v (columns). The invariant of the exact phase is
// that reduced costs c(i,j) − u_i − v_j are ≥ 0 everywhere and 0 on matched pairs; shortest
// augmenting paths keep it until every row is matched, and then (u, v) certify optimality.
//
// Plain augmenting paths from zero potentials need hundreds of Dijkstra steps per row on geometric
// costs (all agents prefer the same slots when they start clustered or far away). An ε-scaling
// auction first finds near-optimal column potentials in a few O(n) bids per row; from those most
// rows are matched at once and the remaining paths are short. The auction is only a warm start:
// the result is exactly optimal whatever it leaves behind.
class Lap {
 public:
  explicit Lap(const CostMatrix& c)
      : c_(c),
        n_(static_cast<int>(c.rows())),
        u_(n_),
        v_(n_, 0.0),
        col_of_row_(n_, -1),
        row_of_col_(n_, -1),
        shortest_(n_),
        via_(n_),
        done_(n_, 0) {}

  std::vector<int> solve() {
    auction();
    std::vector<int> free_rows;
    for (int i = 0; i < n_; ++i) {  // u_i = min_j c(i,j) − v_j is feasible; take the argmin if free
      const double* row = c_.row(i).data();
      int best = 0;
      for (int j = 1; j < n_; ++j)
        if (row[j] - v_[j] < row[best] - v_[best]) best = j;
      u_[i] = row[best] - v_[best];
      if (row_of_col_[best] < 0)
        row_of_col_[best] = i, col_of_row_[i] = best;
      else
        free_rows.push_back(i);
    }
    for (int i : free_rows) augment(i);
    return col_of_row_;
  }

 private:
  // Forward auction (Bertsekas) with ε divided by 8 per phase, from the cost range down to 1e-4 of
  // it. A bid takes the row's best column and raises its price by the margin over the second best
  // plus ε. Capped per phase, since only the prices are used.
  void auction() {
    if (n_ < 2) return;
    const double range = c_.maxCoeff() - c_.minCoeff();
    if (!(range > 0)) return;
    std::vector<double> price(n_, 0.0);
    std::vector<int> owner(n_);
    std::deque<int> unassigned;
    for (double eps = range / 8; eps > 1e-4 * range; eps /= 8) {
      std::fill(owner.begin(), owner.end(), -1);
      for (int i = 0; i < n_; ++i) unassigned.push_back(i);
      for (long bids = 0; !unassigned.empty() && bids < 100L * n_; ++bids) {
        const int i = unassigned.front();
        unassigned.pop_front();
        const double* row = c_.row(i).data();
        double w1 = kInf, w2 = kInf;
        int j1 = 0;
        for (int j = 0; j < n_; ++j) {
          const double w = row[j] + price[j];
          if (w < w1)
            w2 = w1, w1 = w, j1 = j;
          else if (w < w2)
            w2 = w;
        }
        price[j1] += w2 - w1 + eps;
        if (owner[j1] >= 0) unassigned.push_back(owner[j1]);
        owner[j1] = i;
      }
      if (!unassigned.empty()) break;
    }
    for (int j = 0; j < n_; ++j) v_[j] = -price[j];
  }

  // Dijkstra on reduced costs from a free row to the nearest free column, dual update, path flip
  // (the shortest augmenting path step of Jonker–Volgenant).
  void augment(int start) {
    std::fill(shortest_.begin(), shortest_.end(), kInf);
    rows_seen_.clear();
    cols_seen_.clear();
    double reach = 0;  // length of the shortest path found so far
    int row = start, sink = -1;
    while (sink < 0) {
      rows_seen_.push_back(row);
      const double* cost = c_.row(row).data();
      const double base = reach - u_[row];
      double lowest = kInf;
      int next = -1;
      for (int j = 0; j < n_; ++j) {
        if (done_[j]) continue;
        const double d = base + cost[j] - v_[j];
        if (d < shortest_[j]) shortest_[j] = d, via_[j] = row;
        // Among equally short columns prefer a free one: the path ends there.
        if (shortest_[j] < lowest || (shortest_[j] == lowest && row_of_col_[j] < 0 && row_of_col_[next] >= 0))
          lowest = shortest_[j], next = j;
      }
      reach = lowest;
      done_[next] = 1;
      cols_seen_.push_back(next);
      if (row_of_col_[next] < 0)
        sink = next;
      else
        row = row_of_col_[next];
    }
    u_[start] += reach;
    for (int i : rows_seen_)
      if (i != start) u_[i] += reach - shortest_[col_of_row_[i]];
    for (int j : cols_seen_) v_[j] -= reach - shortest_[j], done_[j] = 0;
    for (int j = sink;;) {  // every row on the path takes the column it was reached through
      const int i = via_[j];
      row_of_col_[j] = i;
      std::swap(col_of_row_[i], j);
      if (i == start) break;
    }
  }

  const CostMatrix& c_;
  int n_;
  std::vector<double> u_, v_;
  std::vector<int> col_of_row_, row_of_col_;
  std::vector<double> shortest_;  // Dijkstra labels
  std::vector<int> via_;          // row each column was reached from
  std::vector<char> done_;
  std::vector<int> rows_seen_, cols_seen_;
};

}  // namespace

std::vector<int> solve_assignment(const CostMatrix& cost) {
  if (!cost.allFinite()) throw FormationError("assignment: cost matrix has a non-finite entry");
  if (cost.rows() == cost.cols()) return Lap(cost).solve();
  // Square it with zero-cost dummy rows: they absorb the columns no real row should take.
  const bool transpose = cost.rows() > cost.cols();
  const Eigen::Index rows = std::min(cost.rows(), cost.cols()), n = std::max(cost.rows(), cost.cols());
  CostMatrix square = CostMatrix::Zero(n, n);
  if (transpose)
    square.topRows(rows) = cost.transpose();
  else
    square.topRows(rows) = cost;
  const std::vector<int> col_of_row = Lap(square).solve();
  std::vector<int> out(cost.rows(), -1);
  for (Eigen::Index i = 0; i < rows; ++i) {
    if (transpose)
      out[col_of_row[i]] = static_cast<int>(i);
    else
      out[i] = col_of_row[i];
  }
  return out;
}

}  // namespace dg::formation
