#pragma once
// Ground-truth world of an emulated mission: static obstacles inside a bounding box. It is the
// reference for the collision metrics (design.md §7) and the scene the simulated LiDAR sees.
//
// Scenario YAML, the `world:` section (design.md §6.2):
//   bounds: [[x, y, z], [x, y, z]]          mission box; its bottom face z = min.z is the ground
//   obstacles:
//     - {type: box, min: [x, y, z], max: [x, y, z]}
//     - {type: cylinder, center: [x, y], radius: r, z: [z0, z1]}                  vertical
//     - {type: gap_wall, x: 0, width: 2, thickness: 0.4, center_y: 0}
//         a wall over the world's whole y and z extent, `thickness` along x centred at `x`, with one
//         opening `width` wide centred at `center_y`, open over the full height (two boxes)
//     - {type: forest, seed: 3, count: 40, radius: [0.15, 0.3], region: [[x, y], [x, y]],
//        min_gap: 0.8, keep_clear: [[x, y, r], ...]}
//         `count` vertical trees over the world's z extent, centres uniform in `region`, radius
//         uniform in `radius`; no two trunks closer than `min_gap` (surface to surface, default 0),
//         no trunk within r of a keep_clear point (e.g. the start and the goal). The same seed gives
//         the same forest on every platform.
//
// The ground: `distance()` ignores it (flying low is not a collision in the metrics) while
// `raycast()` hits it, because a real LiDAR sees the ground and the maps should get the same
// returns a real drone would.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

namespace dg::util {
class Yaml;
}

namespace dg::sim {

struct Box {
  Eigen::Vector3d min, max;
};

// Vertical cylinder from z0 to z1.
struct Cylinder {
  Eigen::Vector2d center;
  double radius;
  double z0, z1;
};

struct GapWall {
  double x;
  double width;      // opening along y
  double thickness;  // along x
  double center_y;
};

struct Forest {
  std::uint64_t seed = 0;
  int count = 0;
  double radius_min = 0.15, radius_max = 0.3;
  Eigen::Vector2d region_min, region_max;  // where the trunk centres lie
  double min_gap = 0.0;
  std::vector<Eigen::Vector3d> keep_clear;  // (x, y, r)
};

class World {
 public:
  // Throws std::invalid_argument unless the bounds are finite, min < max, and within
  // ±limits::kMaxWorldCoordinate.
  explicit World(const Eigen::AlignedBox3d& bounds);
  // Throws util::ConfigError naming the file, the key and the reason.
  static World from_yaml(const util::Yaml& world);

  // Each add throws std::invalid_argument on degenerate or non-finite geometry, or when the world
  // would hold more than limits::kMaxObstacles boxes and cylinders (checked before a forest grows).
  void add(const Box& box);
  void add(const Cylinder& cylinder);
  void add(const GapWall& wall);
  void add(const Forest& forest);  // also throws if the trees do not fit the region

  // Signed Euclidean distance to the nearest obstacle surface, negative inside; +infinity without
  // obstacles, NaN at a non-finite p. Exact outside; inside overlapping obstacles it is the depth in
  // the deepest single one.
  double distance(const Eigen::Vector3d& p) const;
  // Range along the unit direction `dir` to the first obstacle or ground hit within max_range;
  // 0 when the origin is inside an obstacle or below the ground; none for non-finite input.
  std::optional<double> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) const;

  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  double ground_z() const { return bounds_.min().z(); }
  const std::vector<Box>& boxes() const { return boxes_; }
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }

 private:
  void make_room(std::size_t more) const;  // throws unless `more` obstacles fit the limit
  Eigen::AlignedBox3d bounds_;
  std::vector<Box> boxes_;
  std::vector<Cylinder> cylinders_;
};

}  // namespace dg::sim
