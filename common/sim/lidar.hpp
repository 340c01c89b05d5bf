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
  // Rays per scan. A real MID360 gives ~20 000 per 0.1 s; 2000 (the scan message's cap) is enough
  // for a 0.1 m local map thanks to the non-repetitive pattern, and ten drones stay cheap to emulate.
  int rays = 2000;
  double rate_hz = 10.0;    // scans per second; the caller (dg-sim) schedules scans at this rate
  double min_range = 0.1;   // blind zone, m
  double max_range = 40.0;  // m; rays without a return within it give no point
  double elevation_min_deg = -30.0;
  double elevation_max_deg = 30.0;
  double range_noise = 0.02;  // standard deviation, m
  std::uint64_t seed = 1;     // noise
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
