#include "sim/lidar.hpp"

#include <cmath>
#include <stdexcept>

namespace dg::sim {
namespace {

// Roberts' R2 sequence (steps 1/g and 1/g², g the plastic number) in 64-bit fixed point: exact
// wrap-around, so ray n of a long flight is as well placed as ray 10.
constexpr std::uint64_t kStepAzimuth = std::uint64_t(0.75487766624669276005 * 0x1.0p64);
constexpr std::uint64_t kStepElevation = std::uint64_t(0.56984029099805326591 * 0x1.0p64);

constexpr double kPi = 3.14159265358979323846;

double unit(std::uint64_t fixed) { return double(fixed >> 11) * 0x1.0p-53; }

}  // namespace

Lidar::Lidar(const LidarParams& p) : params_(p), rng_(p.seed), noise_(0.0, 1.0) {
  const bool finite = std::isfinite(p.rate_hz) && std::isfinite(p.min_range) && std::isfinite(p.max_range) &&
                      std::isfinite(p.elevation_min_deg) && std::isfinite(p.elevation_max_deg) &&
                      std::isfinite(p.range_noise);
  if (!finite) throw std::invalid_argument("lidar: non-finite parameter");
  if (p.rays <= 0) throw std::invalid_argument("lidar: rays must be > 0");
  if (p.rate_hz <= 0.0) throw std::invalid_argument("lidar: rate_hz must be > 0");
  if (p.min_range < 0.0 || p.max_range <= p.min_range)
    throw std::invalid_argument("lidar: ranges must satisfy 0 <= min_range < max_range");
  if (p.elevation_min_deg < -90.0 || p.elevation_max_deg > 90.0 || p.elevation_max_deg <= p.elevation_min_deg)
    throw std::invalid_argument("lidar: elevation must satisfy -90 <= min < max <= 90 degrees");
  if (p.range_noise < 0.0) throw std::invalid_argument("lidar: range_noise must be >= 0");
}

Scan Lidar::scan(const World& world, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude) {
  if (!position.allFinite() || !attitude.coeffs().allFinite() || attitude.norm() < 1e-9)
    throw std::invalid_argument("lidar: the pose must be finite with a non-zero quaternion");
  const Eigen::Matrix3d R = attitude.normalized().toRotationMatrix();
  // Uniform in sin(elevation) is uniform over the solid angle of the band.
  const double s0 = std::sin(params_.elevation_min_deg * kPi / 180.0);
  const double s1 = std::sin(params_.elevation_max_deg * kPi / 180.0);
  Scan out{position, {}};
  out.points.reserve(std::size_t(params_.rays));
  for (int i = 0; i < params_.rays; ++i, ++fired_) {
    const double az = 2.0 * kPi * unit(fired_ * kStepAzimuth);
    const double se = s0 + (s1 - s0) * unit(fired_ * kStepElevation);
    const double ce = std::sqrt(1.0 - se * se);
    const Eigen::Vector3d dir = R * Eigen::Vector3d(ce * std::cos(az), ce * std::sin(az), se);
    const auto range = world.raycast(position, dir, params_.max_range);
    // Drawn for every ray, hit or not, so the noise of ray n does not depend on the scene.
    const double noise = params_.range_noise * noise_(rng_);
    if (!range || *range < params_.min_range) continue;
    out.points.push_back((position + (*range + noise) * dir).cast<float>());
  }
  return out;
}

}  // namespace dg::sim
