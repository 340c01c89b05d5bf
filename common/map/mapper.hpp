#pragma once
// Swarm-wide occupancy map for the DVS search (paper II-C; design.md §2, §4.7): an OctoMap built from
// the FoV clouds of the outline agents, each inserted with its sensor origin so the space along
// every ray is cleared. dg-mapper wraps it: insert() per received dg/swarm/cloud sample,
// serialize() at 2 Hz into dg/map/occupancy, decoded on the reading side by OccupancyMap.
//
// The map is bounded to the mission box (OctoMap's bounding-box limit): only voxels inside it are
// ever touched, so memory and the published map stay bounded whatever the agents see. With that
// limit OctoMap inserts a ray only if its point lies inside the box and within max_range; rays to
// farther points are dropped whole. Forwarded clouds are cut to the planning horizon, which must
// stay below max_range, so in practice this drops only returns from outside the box.
//
// Resolution 0.2 m by default: the narrow gaps of the paper are 1.7–2 m wide, so ±0.1 m resolves
// them to 10 %; it matches the forwarding voxel (one point per mapper voxel per message); and it
// costs half the ray steps and an eighth of the memory of 0.1 m.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "map/cloud.hpp"
#include "map/grid.hpp"

namespace octomap {
class OcTree;
}

namespace dg::map {

struct MapperParams {
  Eigen::AlignedBox3d bounds;  // required: nothing outside is mapped
  double resolution = 0.2;     // m
  double max_range = 10.0;     // m, see above
  std::size_t max_points = kMaxCloudPoints;
};

class Mapper {
 public:
  explicit Mapper(const MapperParams& params);  // throws std::invalid_argument
  ~Mapper();
  Mapper(Mapper&&) noexcept;
  Mapper& operator=(Mapper&&) noexcept;

  // One cloud from a sensor at `origin` (world frame). Rejected clouds change nothing.
  CloudStatus insert(const Eigen::Vector3d& origin, const Points& points);

  // OctoMap binary stream, exactly as OcTree::writeBinaryConst writes it: free/occupied per node.
  // The const writer leaves the live tree's probabilities untouched, unlike writeBinary, which
  // thresholds and prunes them away.
  std::vector<std::uint8_t> serialize() const;

  Occupancy occupancy(const Eigen::Vector3d& p) const;  // unknown outside the bounds

  const MapperParams& params() const { return params_; }
  std::uint64_t insertions() const { return stats_.accepted; }
  const CloudStats& stats() const { return stats_; }

 private:
  MapperParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
  CloudStats stats_;
};

}  // namespace dg::map
