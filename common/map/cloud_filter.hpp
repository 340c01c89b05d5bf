#pragma once
// Cloud forwarding for agents on the formation's outline (paper II-C, V-E): only the points ahead of
// the drone and within its planning horizon go to dg-mapper, thinned to one per mapper voxel and
// capped per message, at a rate the 5G link carries.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "map/cloud.hpp"

namespace dg::map {

struct FovParams {
  double fov_deg;          // full cone angle around the direction of motion
  double horizon;          // m; farther points are not sent
  double voxel;            // m, down-sampling leaf
  std::size_t max_points;  // per message
};

// Points p with |p - origin| <= horizon inside the cone of half angle fov/2 around motion_dir,
// down-sampled to voxel centroids (PCL VoxelGrid), then, if still more than max_points, thinned by
// an even stride over the voxels so no part of the view is dropped wholesale. Deterministic;
// non-finite points are dropped. Throws std::invalid_argument on a zero or non-finite motion_dir,
// a non-finite origin or bad parameters.
Points select_fov_cloud(const Points& points, const Eigen::Vector3d& origin, const Eigen::Vector3d& motion_dir,
                        const FovParams& params);

struct RateLimitParams {
  std::int64_t min_interval_ns = 100'000'000;  // 10 Hz
  std::int64_t window_ns = 200'000'000;
  std::size_t window_points = kMaxCloudPoints;  // points per window (paper V-E: 2000 per 0.2 s)
};

// Per-agent budget for forwarded clouds: a message of n points at mission time t is admitted if the
// previous admitted one is at least min_interval old and the points admitted within (t - window, t]
// stay within window_points. A clock that steps back admits nothing until it passes the last send.
class CloudRateLimiter {
 public:
  explicit CloudRateLimiter(const RateLimitParams& params = {});  // throws std::invalid_argument
  bool admit(std::int64_t t_ns, std::size_t n);

 private:
  RateLimitParams params_;
  std::deque<std::pair<std::int64_t, std::size_t>> sent_;  // (time, points) within the window
  std::size_t in_window_ = 0;
  std::optional<std::int64_t> last_;
};

}  // namespace dg::map
