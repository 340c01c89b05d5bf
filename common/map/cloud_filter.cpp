// The only translation unit of the project that includes PCL.
#include "map/cloud_filter.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <stdexcept>

namespace dg::map {
namespace {

// VoxelGrid indexes voxels with 32-bit integers over the cloud's extent (at most 2 * horizon).
constexpr double kMaxVoxelsPerAxis = 1000.0;
constexpr double kPi = 3.14159265358979323846;

void check(const Eigen::Vector3d& origin, const Eigen::Vector3d& motion_dir, const FovParams& p) {
  if (!origin.allFinite()) throw std::invalid_argument("select_fov_cloud: non-finite origin");
  if (!motion_dir.allFinite() || motion_dir.norm() < 1e-9)
    throw std::invalid_argument("select_fov_cloud: motion_dir must be finite and non-zero");
  if (!(p.fov_deg > 0.0 && p.fov_deg <= 360.0))
    throw std::invalid_argument("select_fov_cloud: fov_deg must be in (0, 360]");
  if (!(p.horizon > 0.0) || !std::isfinite(p.horizon) || !(p.voxel > 0.0) ||
      2.0 * p.horizon / p.voxel > kMaxVoxelsPerAxis)
    throw std::invalid_argument("select_fov_cloud: need horizon > 0, voxel > 0 and 2 * horizon / voxel <= 1000");
  if (p.max_points == 0) throw std::invalid_argument("select_fov_cloud: max_points must be > 0");
}

}  // namespace

Points select_fov_cloud(const Points& points, const Eigen::Vector3d& origin, const Eigen::Vector3d& motion_dir,
                        const FovParams& params) {
  check(origin, motion_dir, params);
  const Eigen::Vector3f o = origin.cast<float>();
  const Eigen::Vector3f axis = motion_dir.normalized().cast<float>();
  const float cos_half = float(std::cos(0.5 * params.fov_deg * kPi / 180.0));
  const float horizon = float(params.horizon);

  auto cone = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cone->reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3f d = p - o;
    const float r = d.norm();  // NaN and inf fail both tests
    if (r <= horizon && d.dot(axis) >= cos_half * r) cone->push_back({p.x(), p.y(), p.z()});
  }
  pcl::PointCloud<pcl::PointXYZ> voxels;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = float(params.voxel);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(cone);
  grid.filter(voxels);  // output in voxel-index order: a stride over it spreads over the view

  const std::size_t n = voxels.size(), keep = std::min(n, params.max_points);
  Points out;
  out.reserve(keep);
  for (std::size_t i = 0; i < keep; ++i) out.push_back(voxels[i * n / keep].getVector3fMap());
  return out;
}

CloudRateLimiter::CloudRateLimiter(const RateLimitParams& p) : params_(p) {
  if (p.min_interval_ns < 0 || p.window_ns <= 0 || p.window_points == 0)
    throw std::invalid_argument("cloud rate limiter: need min_interval >= 0, window > 0 and window_points > 0");
}

bool CloudRateLimiter::admit(std::int64_t t_ns, std::size_t n) {
  if (last_ && t_ns - *last_ < params_.min_interval_ns) return false;
  while (!sent_.empty() && sent_.front().first <= t_ns - params_.window_ns) {
    in_window_ -= sent_.front().second;
    sent_.pop_front();
  }
  if (in_window_ + n > params_.window_points) return false;
  sent_.emplace_back(t_ns, n);
  in_window_ += n;
  last_ = t_ns;
  return true;
}

}  // namespace dg::map
