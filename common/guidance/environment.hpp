#pragma once
// What the guidance needs to know about obstacles, so tests and benchmarks can plan against the
// ground-truth world and dg-guidance against the decoded swarm map. No environment = free space.
#include <Eigen/Core>

namespace dg::sim {
class World;
}
namespace dg::map {
class OccupancyMap;
}

namespace dg::guidance {

class Environment {
 public:
  virtual ~Environment() = default;
  virtual bool occupied(const Eigen::Vector3d& p) const = 0;
  // Signed distance to the nearest obstacle (negative inside, +inf or a clamp value far away);
  // d/dp into *gradient when given (callers ask only where the value is binding).
  virtual double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const = 0;
};

class WorldEnvironment final : public Environment {
 public:
  explicit WorldEnvironment(const sim::World& world) : world_(world) {}
  bool occupied(const Eigen::Vector3d& p) const override;
  // The world has no analytic gradient: central differences (exact away from medial surfaces).
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const override;

 private:
  const sim::World& world_;
};

// The decoded swarm map, and the mission box's floor as a ground plane: agents given the ground
// (planner::AgentParams::ground_z) forward no ground returns, so the map need not hold it.
class MapEnvironment final : public Environment {
 public:
  explicit MapEnvironment(const map::OccupancyMap& map) : map_(map) {}
  bool occupied(const Eigen::Vector3d& p) const override;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const override;

 private:
  const map::OccupancyMap& map_;
};

}  // namespace dg::guidance
