#pragma once
// Dense axis-aligned grid of cubic cells: cell c spans origin + resolution * [c, c + 1) per axis.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace dg::map {

enum class Occupancy : std::uint8_t { unknown, free, occupied };

// Cell of continuous cell coordinates u, clamped to ±2^29 so that points of any finite magnitude
// land in a (far) cell without integer overflow, also in differences of cells.
inline Eigen::Vector3i floor_cell(const Eigen::Vector3d& u) {
  constexpr double kLimit = double(1 << 29);
  const Eigen::Vector3d c = u.array().floor().cwiseMax(-kLimit).cwiseMin(kLimit);
  return c.cast<int>();
}

// A distance d to mapped obstacles at p, with a flat ground at height ground_z as one more
// obstacle: the smaller of d and the height above it (d/dp = +z where the ground is nearer; the
// caller's *gradient is d's otherwise). For maps that leave a known ground out.
inline double above_ground(double d, const Eigen::Vector3d& p, double ground_z, Eigen::Vector3d* gradient) {
  const double height = p.z() - ground_z;
  if (height >= d) return d;
  if (gradient) *gradient = Eigen::Vector3d::UnitZ();
  return height;
}

// The same with a ceiling at ceiling_z, which no scan shows: the top of the mission box, a
// geofence's altitude limit (d/dp = -z where it is nearer).
inline double below_ceiling(double d, const Eigen::Vector3d& p, double ceiling_z, Eigen::Vector3d* gradient) {
  const double room = ceiling_z - p.z();
  if (room >= d) return d;
  if (gradient) *gradient = -Eigen::Vector3d::UnitZ();
  return room;
}

struct GridGeometry {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // min corner, m
  double resolution = 0.1;                           // cell edge, m
  Eigen::Vector3i size = Eigen::Vector3i::Zero();    // cells per axis

  long cells() const { return long(size.x()) * size.y() * size.z(); }
  // x fastest, then y, then z.
  long index(const Eigen::Vector3i& c) const { return c.x() + long(size.x()) * (c.y() + long(size.y()) * c.z()); }
  bool contains(const Eigen::Vector3i& c) const { return (c.array() >= 0).all() && (c.array() < size.array()).all(); }
  Eigen::Vector3i cell(const Eigen::Vector3d& p) const { return floor_cell((p - origin) / resolution); }
  Eigen::Vector3d center(const Eigen::Vector3i& c) const {
    return origin + resolution * (c.cast<double>().array() + 0.5).matrix();
  }
  Eigen::AlignedBox3d box() const { return {origin, origin + resolution * size.cast<double>()}; }
};

}  // namespace dg::map
