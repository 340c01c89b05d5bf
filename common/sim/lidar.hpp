#pragma once
// Simulated MID360-like LiDAR: 360° around the sensor's z axis, a limited vertical field, range
// noise. Like the real sensor the pattern is non-repetitive: every scan fires new directions (a
// low-discrepancy sequence continued from the previous scan), so coverage builds up over scans.
// The sensor sits at the body origin; points come out in the world frame with their sensor origin,
// as a LiDAR-inertial odometry (FAST-LIO2) delivers registered scans.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <vector>

#include "sim/world.hpp"

namespace dg::sim {

struct LidarParams {
  int rays;                                     // rays per scan (at most the scan message's cap)
  double rate_hz;                               // scans per second; the caller (dg-sim) schedules scans at this rate
  double min_range;                             // blind zone, m
  double max_range;                             // m; rays without a return within it give no point
  double elevation_min_deg, elevation_max_deg;  // the vertical field of view, deg
  double range_noise;                           // standard deviation, m
  std::uint64_t seed = 1;                       // noise
};

struct Scan {
  Eigen::Vector3d origin;
  std::vector<Eigen::Vector3f> points;  // world frame, at most LidarParams::rays
};

class Lidar {
 public:
  explicit Lidar(const LidarParams& params);  // throws std::invalid_argument on bad parameters

  // One scan from a drone at `position` with attitude `attitude` (body to world). Advances the
  // pattern and the noise generator. Throws std::invalid_argument on a non-finite pose.
  Scan scan(const World& world, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude);

  const LidarParams& params() const { return params_; }

 private:
  LidarParams params_;
  std::uint64_t fired_ = 0;  // rays fired so far: index into the pattern sequence
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace dg::sim
