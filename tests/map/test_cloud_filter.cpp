#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>

#include "map/cloud_filter.hpp"
#include "params/params.hpp"

namespace {

using dg::map::CloudRateLimiter;
using dg::map::FovParams;
using dg::map::Points;
using dg::map::select_fov_cloud;
using Eigen::Vector3d;
using Eigen::Vector3f;

Points ball(int n, float radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-radius, radius);
  Points out;
  while (int(out.size()) < n) {
    const Vector3f p(u(rng), u(rng), u(rng));
    if (p.norm() <= radius) out.push_back(p);
  }
  return out;
}

bool in_cone(const Vector3f& p, const Vector3f& o, const Vector3f& axis, double fov_deg, double horizon) {
  const Vector3f d = p - o;
  return d.norm() <= horizon + 1e-4 && d.dot(axis) >= std::cos(0.5 * fov_deg * M_PI / 180.0) * d.norm() - 1e-4;
}

TEST(FovCloud, KeepsOnlyPointsAheadWithinTheHorizonAndCoversThem) {
  const Vector3f shift(3, -2, 1.5);
  Points pts = ball(30000, 10.0f, 1);
  for (auto& p : pts) p += shift;
  const Vector3d origin = shift.cast<double>(), motion(1, 1, 0);
  FovParams params = dg::params::defaults().agent.fov;
  params.max_points = 100000;  // no cap here
  const Points out = select_fov_cloud(pts, origin, motion, params);
  const Vector3f axis = motion.normalized().cast<float>();
  ASSERT_GT(out.size(), 1000u);
  for (const auto& p : out) EXPECT_TRUE(in_cone(p, shift, axis, 120, 7.0)) << p.transpose();
  // Every selected input point has a voxel centroid near it; no point behind is kept.
  const float diag = float(params.voxel * std::sqrt(3.0));
  int behind = 0;
  for (std::size_t i = 0; i < pts.size(); i += 37) {
    const Vector3f& p = pts[i];
    if (!in_cone(p, shift, axis, 120, 7.0)) {
      behind += (p - shift).dot(axis) < 0;
      continue;
    }
    float best = 1e9f;
    for (const auto& q : out) best = std::min(best, (q - p).norm());
    EXPECT_LE(best, diag);
  }
  EXPECT_GT(behind, 100);
}

TEST(FovCloud, DownSamplesADenseWallToAboutOnePointPerVoxel) {
  // 20 000 points on a 2 m x 2 m patch 3 m ahead: ~100 voxels of 0.2 m.
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1, 1);
  Points wall;
  for (int i = 0; i < 20000; ++i) wall.push_back({3.0f, u(rng), 1.5f + u(rng)});
  const Points out = select_fov_cloud(wall, {0, 0, 1.5}, {1, 0, 0}, dg::params::defaults().agent.fov);
  EXPECT_GE(out.size(), 100u);
  EXPECT_LE(out.size(), 121u);  // 11 x 11 when the patch straddles voxel borders
}

TEST(FovCloud, CapIsDeterministicAndSpreadOverTheView) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> y(-5, 5), z(0, 3);
  Points wall;
  for (int i = 0; i < 20000; ++i) wall.push_back({4.0f, y(rng), z(rng)});
  const Points a = select_fov_cloud(wall, {0, 0, 1.5}, {1, 0, 0}, dg::params::defaults().agent.fov);
  const Points b = select_fov_cloud(wall, {0, 0, 1.5}, {1, 0, 0}, dg::params::defaults().agent.fov);
  ASSERT_EQ(a.size(), 500u);
  EXPECT_EQ(a, b);
  // Spread: every 1 m x 1 m tile of the wall keeps some points.
  int tiles[10][3] = {};
  for (const auto& p : a) ++tiles[std::min(9, int(p.y() + 5))][std::min(2, int(p.z()))];
  for (auto& row : tiles)
    for (int t : row) EXPECT_GT(t, 5);
}

TEST(FovCloud, DropsNonFinitePointsAndRejectsBadArguments) {
  Points pts = {{1, 0, 0}, {NAN, 0, 0}, {INFINITY, 0, 0}, {2, 0.1f, 0}};
  EXPECT_EQ(select_fov_cloud(pts, {0, 0, 0}, {1, 0, 0}, dg::params::defaults().agent.fov).size(), 2u);
  EXPECT_TRUE(select_fov_cloud(pts, {0, 0, 0}, {-1, 0, 0}, dg::params::defaults().agent.fov).empty());  // all behind
  EXPECT_TRUE(select_fov_cloud({}, {0, 0, 0}, {1, 0, 0}, dg::params::defaults().agent.fov).empty());
  EXPECT_THROW(select_fov_cloud(pts, {0, 0, 0}, {0, 0, 0}, dg::params::defaults().agent.fov), std::invalid_argument);
  EXPECT_THROW(select_fov_cloud(pts, {0, 0, 0}, {NAN, 1, 0}, dg::params::defaults().agent.fov), std::invalid_argument);
  EXPECT_THROW(select_fov_cloud(pts, {0, NAN, 0}, {1, 0, 0}, dg::params::defaults().agent.fov), std::invalid_argument);
  FovParams p = dg::params::defaults().agent.fov;
  p.voxel = 0.001;  // VoxelGrid's 32-bit voxel index would overflow
  EXPECT_THROW(select_fov_cloud(pts, {0, 0, 0}, {1, 0, 0}, p), std::invalid_argument);
  p = dg::params::defaults().agent.fov;
  p.fov_deg = 0;
  EXPECT_THROW(select_fov_cloud(pts, {0, 0, 0}, {1, 0, 0}, p), std::invalid_argument);
}

constexpr std::int64_t kMs = 1'000'000;

TEST(CloudRateLimiter, PassesThePapersRateAndCapsEveryWindow) {
  CloudRateLimiter paper;
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(paper.admit(i * 100 * kMs, 500)) << i;  // 500 @ 10 Hz
  EXPECT_FALSE(paper.admit(4950 * kMs, 500));                                      // 50 ms after the last: too soon

  // Random senders: in no 0.2 s window more than 2000 points, never two sends 0.1 s apart.
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> gap(1, 150), size(0, 2100);
  CloudRateLimiter limiter;
  std::deque<std::pair<std::int64_t, std::size_t>> sent;
  std::int64_t t = 0;
  int admitted = 0;
  for (int i = 0; i < 2000; ++i) {
    t += gap(rng) * kMs;
    const std::size_t n = std::size_t(size(rng));
    if (!limiter.admit(t, n)) continue;
    ++admitted;
    if (!sent.empty()) {
      EXPECT_GE(t - sent.back().first, 100 * kMs);
    }
    sent.emplace_back(t, n);
    std::size_t window = 0;
    for (const auto& [ts, k] : sent) window += ts > t - 200 * kMs ? k : 0;
    EXPECT_LE(window, 2000u);
  }
  EXPECT_GT(admitted, 300);
}

TEST(CloudRateLimiter, AFullWindowBlocksUntilItPasses) {
  CloudRateLimiter l;
  EXPECT_TRUE(l.admit(0, 2000));
  EXPECT_FALSE(l.admit(100 * kMs, 1));
  EXPECT_FALSE(l.admit(199 * kMs, 1));
  EXPECT_TRUE(l.admit(200 * kMs, 2000));
  EXPECT_FALSE(l.admit(100 * kMs, 0));  // the clock stepped back
  EXPECT_FALSE(l.admit(500 * kMs, 2001));
}

}  // namespace
