#pragma once
// Shared by the path search and global path tests: distance fields on a 10 x 10 x 2 m grid of
// 0.2 m cells (x, y from -5 m, z from 0), empty or with a wall across y and z at x in (-0.2, 0.2)
// that has one opening: the cells whose centre y lies in (lo, hi) stay free, as the swarm map sees a
// gap wall.
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

#include "map/distance_field.hpp"

namespace dg::test {

inline map::DistanceField field_of(const std::function<bool(const Eigen::Vector3d&)>& occupied_at) {
  map::GridGeometry g;
  g.origin = Eigen::Vector3d(-5.0, -5.0, 0.0);
  g.resolution = 0.2;
  g.size = Eigen::Vector3i(50, 50, 10);
  std::vector<std::uint8_t> occupied(std::size_t(g.cells()), 0);
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) occupied[std::size_t(g.index({x, y, z}))] = occupied_at(g.center({x, y, z}));
  map::DistanceField field;
  field.compute(g, occupied, 5.0);
  return field;
}

inline map::DistanceField empty_field() {
  return field_of([](const Eigen::Vector3d&) { return false; });
}

inline map::DistanceField wall_field(double lo, double hi) {
  return field_of(
      [lo, hi](const Eigen::Vector3d& c) { return c.x() > -0.2 && c.x() < 0.2 && !(c.y() > lo && c.y() < hi); });
}

}  // namespace dg::test
