#pragma once
// The reading side of dg/map/occupancy (used by dg-guidance): decodes the mapper's OctoMap binary
// into a dense grid over the map's bounds, for O(1) occupancy queries in the DVS search, and a
// signed distance field for the DVS optimizer's slot clearance. Unknown space reads as not occupied
// and as free in the distance field, as in LocalMap: the guidance plans through space no outline
// agent has seen yet, and the agents' own maps and replanning keep them safe there.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "map/distance_field.hpp"
#include "map/grid.hpp"

namespace dg::map {

struct MapDecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Why the dense grid over `bounds` at `resolution` is refused, or "" when it is not: bounds not
// finite, beyond the octree's extent, or more voxels than limits::kMaxGridAxisCells on an axis or
// limits::kMaxGridCells in all (counted a voxel more per axis than the box spans, so never fewer
// than decode() finds). The scenario loader asks it of a world before a mission flies.
std::string grid_problem(const Eigen::AlignedBox3d& bounds, double resolution);

class OccupancyMap {
 public:
  // `octree`, `bounds` and `resolution` as in msg::OccupancyMap. The bytes are checked before
  // OctoMap reads them (its reader trusts its input and recurses without limit on corrupt data).
  // Throws MapDecodeError naming the problem: not an OcTree binary, truncated or trailing data,
  // a structure deeper than the octree, a resolution other than `resolution`, or bounds that
  // grid_problem refuses.
  static OccupancyMap decode(const std::vector<std::uint8_t>& octree, const Eigen::AlignedBox3d& bounds,
                             double resolution, double max_distance = 5.0);

  Occupancy occupancy(const Eigen::Vector3d& p) const;  // unknown outside the bounds
  bool occupied(const Eigen::Vector3d& p) const { return occupancy(p) == Occupancy::occupied; }
  // The map as a recording or a viewer shows it: one point per occupied voxel, x fastest, then y, z.
  std::vector<Eigen::Vector3d> occupied_centres() const;
  // Signed distance to the nearest occupied voxel, m; d/dp into *gradient when given.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const {
    return field_.distance(p, gradient);
  }

  const GridGeometry& grid() const { return grid_; }
  const DistanceField& field() const { return field_; }
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }  // the mission box; its floor is the ground

 private:
  Eigen::AlignedBox3d bounds_;
  GridGeometry grid_;
  std::vector<Occupancy> cells_;
  DistanceField field_;
};

}  // namespace dg::map
