#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "map/cloud_filter.hpp"
#include "map/mapper.hpp"
#include "map/occupancy_map.hpp"
#include "params/params.hpp"
#include "sim/lidar.hpp"

namespace {

using dg::map::CloudStatus;
using dg::map::MapDecodeError;
using dg::map::Mapper;
using dg::map::MapperParams;
using dg::map::Occupancy;
using dg::map::OccupancyMap;
using dg::map::Points;
using Eigen::Vector3d;

const Eigen::AlignedBox3d kBounds(Vector3d(-10, -5, 0), Vector3d(10, 5, 4));
// Off the 0.2 m lattice: wall faces at x = -0.15 and 0.25, opening y in (-0.95, 1.05).
const dg::sim::GapWall kWall{0.05, 2.0, 0.4, 0.05};

dg::sim::World gap_world() {
  dg::sim::World w(kBounds);
  w.add(kWall);
  return w;
}

// Outline agents fly along x through the opening at 2 m/s; each forwards its FoV cloud as dg-agent
// does (paper V-E) and the mapper inserts it.
struct Flight {
  std::vector<double> lanes_y{-0.4, 0.4};
  double z = 1.5, x0 = -6.0, x1 = 4.0, speed = 2.0;
};

Mapper fly(const dg::sim::World& w, const Flight& f, std::vector<Vector3d>* path = nullptr) {
  Mapper mapper(MapperParams{kBounds});
  std::vector<dg::sim::Lidar> lidars;
  std::vector<dg::map::CloudRateLimiter> limiters(f.lanes_y.size());
  for (std::size_t i = 0; i < f.lanes_y.size(); ++i) {
    dg::sim::LidarParams p = dg::params::defaults().lidar;
    p.seed = 7 + i;
    lidars.emplace_back(p);
  }
  const double dt = 0.1;
  for (int k = 0; f.x0 + f.speed * k * dt <= f.x1; ++k)
    for (std::size_t i = 0; i < f.lanes_y.size(); ++i) {
      const Vector3d pos(f.x0 + f.speed * k * dt, f.lanes_y[i], f.z);
      if (path) path->push_back(pos);
      const auto scan = lidars[i].scan(w, pos, Eigen::Quaterniond::Identity());
      const Points cloud = dg::map::select_fov_cloud(scan.points, pos, {1, 0, 0}, dg::params::defaults().agent.fov);
      if (limiters[i].admit(std::int64_t(k) * 100'000'000, cloud.size())) {
        EXPECT_EQ(mapper.insert(pos, cloud), CloudStatus::accepted);
      }
    }
  return mapper;
}

OccupancyMap round_trip(const Mapper& m) {
  return OccupancyMap::decode(m.serialize(), m.params().bounds, m.params().resolution);
}

TEST(Mapper, GapWallFlightMapsTheWallNearThePathAndKeepsTheOpeningFree) {
  std::vector<Vector3d> path;
  const Flight f;
  const Mapper mapper = fly(gap_world(), f, &path);
  const OccupancyMap map = round_trip(mapper);
  const auto& g = map.grid();
  const double res = g.resolution;
  const auto near_path = [&](const Vector3d& c) {
    for (const auto& p : path)
      if ((p - c).norm() <= 2.0) return true;
    return false;
  };
  // Wall voxels: the layer holding the approach face x = -0.15, within 2 m of the flown path.
  int wall = 0, wall_hit = 0, opening = 0, opening_occupied = 0, below = 0, below_free = 0;
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Vector3d c = g.center({x, y, z});
        const bool in_opening_y = std::abs(c.y() - kWall.center_y) < 0.5 * kWall.width - res;
        if (std::abs(c.x() - (-0.1)) < 1e-6 && std::abs(c.y() - kWall.center_y) > 0.5 * kWall.width && near_path(c)) {
          ++wall;
          wall_hit += map.occupied(c);
        }
        // The opening's inner part, through the wall's thickness. Below the flight height rays
        // through it reach the ground behind the wall and clear it; above, nothing returns.
        if (c.x() > -0.15 && c.x() < 0.25 && in_opening_y && c.z() > 0.2) {
          ++opening;
          opening_occupied += map.occupied(c);
          if (c.z() < f.z) {
            ++below;
            below_free += map.occupancy(c) == Occupancy::free;
          }
        }
      }
  ASSERT_GT(wall, 100);
  EXPECT_GE(double(wall_hit) / wall, 0.9) << wall_hit << " of " << wall;
  ASSERT_GT(opening, 100);
  EXPECT_EQ(opening_occupied, 0);
  EXPECT_GE(double(below_free) / below, 0.9) << below_free << " of " << below;
  // The guidance sees the opening's half width at its centre, to a voxel.
  EXPECT_NEAR(map.distance({0.05, kWall.center_y, 1.5}), 0.5 * kWall.width, res);
  Vector3d grad;
  map.distance({0.05, kWall.center_y + 0.5, 1.5}, &grad);
  EXPECT_LT(grad.y(), -0.5);  // pushes back to the middle
}

TEST(Mapper, SerializationRoundTripKeepsEveryVoxel) {
  const Mapper mapper = fly(gap_world(), Flight{});
  const OccupancyMap map = round_trip(mapper);
  const auto& g = map.grid();
  int known = 0;
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Vector3d c = g.center({x, y, z});
        const Occupancy s = mapper.occupancy(c);
        if (kBounds.contains(c)) {
          ASSERT_EQ(map.occupancy(c), s) << c.transpose();
        }
        known += s != Occupancy::unknown;
      }
  EXPECT_GT(known, 5000);
  // Serializing leaves the live tree as it was (the const writer): same bytes twice.
  EXPECT_EQ(mapper.serialize(), mapper.serialize());
  EXPECT_EQ(mapper.insertions(), mapper.stats().accepted);
}

TEST(OccupancyMap, OccupiedCentresAreEveryOccupiedVoxelOnce) {
  const OccupancyMap map = round_trip(fly(gap_world(), Flight{}));
  const auto& g = map.grid();
  long occupied = 0;
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) occupied += map.occupancy(g.center({x, y, z})) == Occupancy::occupied;
  const auto centres = map.occupied_centres();
  ASSERT_GT(occupied, 100);
  ASSERT_EQ(long(centres.size()), occupied);
  long last = -1;
  for (const auto& c : centres) {
    EXPECT_TRUE(map.occupied(c)) << c.transpose();
    EXPECT_LT((g.center(g.cell(c)) - c).norm(), 1e-9) << "a voxel's centre: " << c.transpose();
    EXPECT_GT(g.index(g.cell(c)), last) << "each voxel once, in grid order";
    last = g.index(g.cell(c));
  }
}

TEST(Mapper, StreamIsOctoMapsWriteBinaryConstOfTheSameInsertions) {
  // The reference: OctoMap itself, bounded the same way, fed the same clouds.
  octomap::OcTree reference(0.2);
  octomap::point3d lo(-10, -5, 0), hi(10, 5, 4);
  reference.setBBXMin(lo);
  reference.setBBXMax(hi);
  reference.useBBXLimit(true);
  Mapper mapper(MapperParams{kBounds});
  const dg::sim::World w = gap_world();
  dg::sim::Lidar lidar(dg::params::defaults().lidar);
  for (int k = 0; k < 10; ++k) {
    const Vector3d pos(-4.0 + 0.3 * k, 0.2, 1.5);
    const Points cloud = dg::map::select_fov_cloud(lidar.scan(w, pos, Eigen::Quaterniond::Identity()).points, pos,
                                                   {1, 0, 0}, dg::params::defaults().agent.fov);
    ASSERT_EQ(mapper.insert(pos, cloud), CloudStatus::accepted);
    octomap::Pointcloud pc;
    for (const auto& p : cloud) pc.push_back(p.x(), p.y(), p.z());
    reference.insertPointCloud(pc, octomap::point3d(float(pos.x()), float(pos.y()), float(pos.z())),
                               mapper.params().max_range);
  }
  std::ostringstream expected(std::ios::binary);
  reference.writeBinaryConst(expected);
  const auto bytes = mapper.serialize();
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), expected.str());
}

TEST(Mapper, IsBoundedToItsBox) {
  Mapper mapper(MapperParams{kBounds});
  // From outside the box, through it, to points on both sides.
  Points pts;
  for (int i = -40; i <= 40; ++i) pts.push_back({float(i) * 0.5f, 1.0f, 1.0f});
  ASSERT_EQ(mapper.insert({-15, 1, 1}, pts), CloudStatus::accepted);
  const Eigen::AlignedBox3d wide(kBounds.min() - Vector3d(6, 6, 6), kBounds.max() + Vector3d(6, 6, 6));
  const OccupancyMap map = OccupancyMap::decode(mapper.serialize(), wide, 0.2);
  const auto& g = map.grid();
  int inside = 0;
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        const Vector3d c = g.center({x, y, z});
        const bool known = map.occupancy(c) != Occupancy::unknown;
        // OctoMap's box is the voxels holding its corners: allow one voxel of slack.
        const bool within =
            (c.array() > kBounds.min().array() - 0.2).all() && (c.array() < kBounds.max().array() + 0.2).all();
        if (known) {
          EXPECT_TRUE(within) << c.transpose();
        }
        inside += known;
      }
  EXPECT_GT(inside, 10);
  // Coordinates far beyond the octree's reach (and max_range) change nothing; nothing wraps around.
  const auto before = mapper.serialize();
  EXPECT_EQ(mapper.insert({1e12, 0, 1}, {{1e30f, 0, 0}, {0, 1, 1}}), CloudStatus::accepted);
  EXPECT_EQ(mapper.insert({0, 0, 1}, {{1e30f, 0, 0}, {-1e30f, 1, 1}}), CloudStatus::accepted);
  EXPECT_EQ(mapper.serialize(), before);
}

TEST(Mapper, RejectsNonFiniteAndOversizeCloudsWholeAndCountsThem) {
  Mapper mapper = fly(gap_world(), Flight{});
  const auto before = mapper.serialize();
  const auto accepted = mapper.stats().accepted;
  Points nan_cloud(300, Eigen::Vector3f(1, 2, 1));
  nan_cloud[150].z() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(mapper.insert({0, 0, 1}, nan_cloud), CloudStatus::non_finite);
  Points inf_cloud(10, Eigen::Vector3f(1, 2, 1));
  inf_cloud[0].x() = std::numeric_limits<float>::infinity();
  EXPECT_EQ(mapper.insert({0, 0, 1}, inf_cloud), CloudStatus::non_finite);
  EXPECT_EQ(mapper.insert({NAN, 0, 1}, Points(10, Eigen::Vector3f(1, 2, 1))), CloudStatus::non_finite);
  EXPECT_EQ(mapper.insert({0, 0, 1}, Points(2001, Eigen::Vector3f(1, 2, 1))), CloudStatus::oversize);
  EXPECT_EQ(mapper.stats().non_finite, 3u);
  EXPECT_EQ(mapper.stats().oversize, 1u);
  EXPECT_EQ(mapper.stats().rejected(), 4u);
  EXPECT_EQ(mapper.stats().accepted, accepted);
  EXPECT_EQ(mapper.serialize(), before);  // nothing half-applied
  EXPECT_EQ(mapper.insert({0, 0, 1}, Points(2000, Eigen::Vector3f(1, 2, 1))), CloudStatus::accepted);
}

std::string decode_error(const std::vector<std::uint8_t>& bytes, double res = 0.2) {
  try {
    OccupancyMap::decode(bytes, kBounds, res);
  } catch (const MapDecodeError& e) {
    return e.what();
  }
  return "";
}

TEST(OccupancyMap, RefusesCorruptBytesWithoutCrashing) {
  const auto good = fly(gap_world(), Flight{}).serialize();
  ASSERT_EQ(decode_error(good), "");
  EXPECT_NE(decode_error(good, 0.1).find("resolution"), std::string::npos);
  // Every truncation, and trailing bytes.
  const std::size_t data = std::string(good.begin(), good.end()).find("data\n") + 5;
  for (std::size_t n = 0; n < good.size(); n += 1 + (n > data + 64 ? 97 : 0))
    EXPECT_NE(decode_error({good.begin(), good.begin() + long(n)}), "") << n;
  auto longer = good;
  longer.push_back(0);
  EXPECT_NE(decode_error(longer).find("trailing"), std::string::npos);
  // A header over a stream of 'every child is an inner node': OctoMap's reader would recurse
  // until the stack overflows.
  std::vector<std::uint8_t> deep(good.begin(), good.begin() + long(data));
  deep.insert(deep.end(), 4096, 0xff);
  EXPECT_NE(decode_error(deep).find("deeper"), std::string::npos);
  // Random bytes, and random bytes behind a valid header.
  std::mt19937 rng(8);
  for (int i = 0; i < 50; ++i) {
    std::vector<std::uint8_t> junk(1 + rng() % 2000);
    for (auto& b : junk) b = std::uint8_t(rng());
    EXPECT_NE(decode_error(junk), "");
    std::vector<std::uint8_t> tail(good.begin(), good.begin() + long(data));
    tail.insert(tail.end(), junk.begin(), junk.end());
    EXPECT_NE(decode_error(tail), "");
  }
  EXPECT_THROW(OccupancyMap::decode(good, Eigen::AlignedBox3d(Vector3d(0, 0, 0), Vector3d(-1, 1, 1)), 0.2),
               MapDecodeError);
}

}  // namespace
