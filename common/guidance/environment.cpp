#include "guidance/environment.hpp"

#include "map/occupancy_map.hpp"
#include "sim/world.hpp"

namespace dg::guidance {

bool WorldEnvironment::occupied(const Eigen::Vector3d& p) const { return world_.distance(p) < 0.0; }

double WorldEnvironment::distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  if (gradient) {
    constexpr double h = 1e-5;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d dp = h * Eigen::Vector3d::Unit(k);
      (*gradient)(k) = (world_.distance(p + dp) - world_.distance(p - dp)) / (2.0 * h);
    }
  }
  return world_.distance(p);
}

bool MapEnvironment::occupied(const Eigen::Vector3d& p) const {
  return p.z() < map_.bounds().min().z() || map_.occupied(p);
}

double MapEnvironment::distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  return map::above_ground(map_.distance(p, gradient), p, map_.bounds().min().z(), gradient);
}

}  // namespace dg::guidance
