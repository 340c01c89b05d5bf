#pragma once
// Signed Euclidean distance field over a dense grid, for trajectory optimizers: value and gradient
// anywhere by trilinear interpolation of the cell-centre values.
//
// Cell values come from an exact EDT (Felzenszwalb–Huttenlocher, separable, O(cells)), centre to
// centre as in Voxblox or Fast-Planner: a free cell holds the distance to the nearest occupied
// centre, an occupied cell minus (the distance to the nearest free centre - one cell). The zero level
// thus passes through the centres of the occupied cells bordering free space — the best estimate of
// where a LiDAR-built surface lies, since a hit only says the surface crosses that cell — and the
// slope is 1 on both sides. The true surface may be up to half a cell nearer (√3/2 across a
// diagonal): clearance margins must include that. Values are clamped to ±max_distance; outside
// the grid the field reads +max_distance with zero gradient.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "map/grid.hpp"

namespace dg::map {

class DistanceField {
 public:
  // occupied: one flag per cell of `grid` in GridGeometry::index order, nonzero = occupied.
  // Throws std::invalid_argument on a size mismatch, fewer than 2 or more than 4096 cells on an
  // axis, or max_distance <= 0.
  void compute(const GridGeometry& grid, const std::vector<std::uint8_t>& occupied, double max_distance);

  // No occupied cell: max_distance everywhere, at no cost.
  void clear(const GridGeometry& grid, double max_distance);

  // Signed distance at p, m; writes d/dp to *gradient when given.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;
  // Value at a cell centre (the grid must contain c).
  double at(const Eigen::Vector3i& c) const {
    return value_.empty() ? max_distance_ : value_[std::size_t(grid_.index(c))];
  }

  const GridGeometry& grid() const { return grid_; }
  double max_distance() const { return max_distance_; }

 private:
  GridGeometry grid_;
  double max_distance_ = 0.0;
  std::vector<float> value_;
  // Scratch reused between updates: squared distances in cells to the nearest occupied (outside)
  // or free (inside) centre, and res * sqrt(i) up to the clamp.
  std::vector<float> outside_, inside_, root_;
};

}  // namespace dg::map
