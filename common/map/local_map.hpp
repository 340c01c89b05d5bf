#pragma once
// An agent's local map (paper II-C, design.md §4.7): a rolling occupancy grid that follows the drone,
// built from its own scans, and the signed distance field its trajectory optimizer reads.
//
// Each scan recentres the window on the sensor origin (cells that leave are forgotten, cells that
// enter are unknown), then updates log-odds along every ray: free up to the point, occupied at the
// point. As in OctoMap a cell changes at most once per scan and a hit wins over a miss, so a thin
// obstacle grazed by many rays is not erased by them. Rays are clipped to the window; a point
// outside it only clears space.
//
// Unknown space policy: the distance field treats unknown as free. Treating it as occupied would
// wall the drone in at the edge of the ±30° vertical field and behind every obstacle, so the
// optimizer would find no trajectory at all; being safe in unknown space is the planner's job — its
// horizon stays inside the sensed range, it replans at 5 Hz as new space is seen, and the LiDAR
// sees 360° around. `occupancy()` still tells unknown from free for anyone who needs to know.
// Unknown cells beside an occupied one are the exception (`unknown_margin`): they are an obstacle's
// hidden side, and a drone rounding a trunk flies there next. Seen only at grazing angles, that side
// read up to 7 cm further than it is 0.4 s ahead of a drone at 2 m/s, 0.2 m from the bark, beyond
// the half cell the planner allows for (tests/planner/test_agent.cpp).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "map/cloud.hpp"
#include "map/distance_field.hpp"
#include "map/grid.hpp"

namespace dg::map {

struct LocalMapParams {
  Eigen::Vector3d size;  // window, m, centred on the latest sensor origin
  double resolution;     // m
  double max_distance;   // distance field clamp, m, and its value outside the window
  std::size_t max_points = kMaxCloudPoints;
  // m: unknown cells this close to an occupied one horizontally count as occupied in the distance
  // field. See the unknown space policy above.
  double unknown_margin;
  // Log-odds update per scan (hit, miss), clamped to [clamp_min, clamp_max]; occupied above 0.
  float hit, miss;
  float clamp_min, clamp_max;
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapParams& params);  // throws std::invalid_argument

  // Recentres on `origin` and integrates the scan. A rejected scan (see CloudStats) changes nothing.
  CloudStatus insert(const Eigen::Vector3d& origin, const Points& points);

  Occupancy occupancy(const Eigen::Vector3d& p) const;  // unknown outside the window
  // Signed distance to the nearest occupied cell, m; d/dp into *gradient when given.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const {
    return field().distance(p, gradient);
  }

  const GridGeometry& grid() const { return grid_; }
  // Brought up to date on the first query after the window moved or a cell changed state, so a
  // planner replanning at 5 Hz pays one EDT per replan whatever the scan rate, and none while
  // nothing changes. Not thread-safe, like the rest of the map.
  const DistanceField& field() const;
  const CloudStats& stats() const { return stats_; }
  const LocalMapParams& params() const { return params_; }

 private:
  void recentre(const Eigen::Vector3d& origin);
  void integrate(const Eigen::Vector3d& origin, const Points& points);
  void shade_unknown() const;  // marks, in window_occupied_, the unknown cells within unknown_margin
  void update(long slot, std::int16_t delta) {
    std::int16_t& v = cells_[std::size_t(slot)].log_odds;
    const int was = v == kUnknown ? 0 : v;
    v = std::int16_t(std::clamp(was + delta, int(clamp_min_), int(clamp_max_)));
    if ((v > 0) == (was > 0)) return;
    occupied_ += v > 0 ? 1 : -1;
    field_stale_ = true;
  }
  // The cells live in a ring buffer over global cells (as in Fast-Planner's local map): a window
  // cell c (0 <= c < size) is stored at slot (min_cell_ + c) mod size per axis, so moving the
  // window only resets the slabs that enter it instead of copying the whole grid every scan.
  // ring_[a][c] is that slot's index term along axis a, so a ray step is one table read.
  long slot(const Eigen::Vector3i& c) const { return ring_[0][c.x()] + ring_[1][c.y()] + ring_[2][c.z()]; }
  void set_ring();

  LocalMapParams params_;
  GridGeometry grid_;
  Eigen::Vector3i min_cell_;  // window corner in global cells (multiples of the resolution)
  // Four bytes a cell, in one array: a ray step touches one cache line, and a window of 400 000
  // cells stays small enough to be cached while a scan is integrated.
  struct Cell {
    std::int16_t log_odds;  // in 1/kLogOddsScale, kUnknown where never observed
    std::uint16_t mark;     // 2 * scan + 1 if that scan hit the cell, 2 * scan if it missed it
  };
  static constexpr std::int16_t kUnknown = std::numeric_limits<std::int16_t>::min();
  std::int16_t hit_, miss_, clamp_min_, clamp_max_;  // the parameters in 1/kLogOddsScale
  std::vector<Cell> cells_;                          // by slot
  Eigen::Vector3i offset_;                           // min_cell_ mod size: the slot of window cell 0
  std::vector<long> ring_[3];
  std::vector<Eigen::Vector3i> shade_;                 // cell offsets within unknown_margin
  long occupied_ = 0;                                  // cells in the window: none, and the field needs no EDT
  mutable std::vector<std::uint8_t> window_occupied_;  // in window order: the distance field's input
  std::vector<long> hits_;
  std::vector<std::pair<float, std::uint32_t>> order_;  // (azimuth, point) of the scan's rays
  std::uint16_t scan_ = 0;                              // 1 … 2^15 - 1, then the marks are reset
  mutable DistanceField field_;
  mutable bool field_stale_ = true;
  CloudStats stats_;
};

}  // namespace dg::map
