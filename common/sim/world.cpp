#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "limits/limits.hpp"
#include "util/yaml.hpp"

namespace dg::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void invalid(const std::string& what) { throw std::invalid_argument(what); }

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

double box_distance(const Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = 0.5 * (b.min + b.max);
  const Eigen::Vector3d q = (p - c).cwiseAbs() - 0.5 * (b.max - b.min);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double cylinder_distance(const Cylinder& c, const Eigen::Vector3d& p) {
  const Eigen::Vector2d q((p.head<2>() - c.center).norm() - c.radius,
                          std::abs(p.z() - 0.5 * (c.z0 + c.z1)) - 0.5 * (c.z1 - c.z0));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Narrows [t0, t1] to where o + t d lies within [lo, hi] on one axis; false when that is empty.
bool clip_slab(double o, double d, double lo, double hi, double& t0, double& t1) {
  if (std::abs(d) < 1e-15) return o >= lo && o <= hi && t0 <= t1;
  double ta = (lo - o) / d, tb = (hi - o) / d;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
  return t0 <= t1;
}

std::optional<double> box_entry(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) {
  double t0 = 0.0, t1 = max_range;
  for (int i = 0; i < 3; ++i)
    if (!clip_slab(o[i], d[i], b.min[i], b.max[i], t0, t1)) return std::nullopt;
  return t0;
}

std::optional<double> cylinder_entry(const Cylinder& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                     double max_range) {
  double t0 = 0.0, t1 = max_range;
  const Eigen::Vector2d rel = o.head<2>() - c.center;
  const double a = d.head<2>().squaredNorm();
  const double cc = rel.squaredNorm() - c.radius * c.radius;
  if (a < 1e-30) {
    if (cc > 0.0) return std::nullopt;
  } else {
    const double b = rel.dot(d.head<2>());
    const double disc = b * b - a * cc;
    if (disc < 0.0) return std::nullopt;
    const double s = std::sqrt(disc);
    t0 = std::max(t0, (-b - s) / a);
    t1 = std::min(t1, (-b + s) / a);
    if (t0 > t1) return std::nullopt;
  }
  if (!clip_slab(o.z(), d.z(), c.z0, c.z1, t0, t1)) return std::nullopt;
  return t0;
}

// Uniform in [0, 1) from the engine's bits: std::uniform_real_distribution differs between
// standard libraries, and a forest must not change with the platform.
double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

Eigen::Vector3d vec3(const util::Yaml& y) {
  const auto v = y.as<std::vector<double>>();
  if (v.size() != 3) y.fail("expected [x, y, z]");
  return {v[0], v[1], v[2]};
}

Eigen::Vector2d vec2(const util::Yaml& y) {
  const auto v = y.as<std::vector<double>>();
  if (v.size() != 2) y.fail("expected [x, y]");
  return {v[0], v[1]};
}

void add_obstacle(World& world, const util::Yaml& y) {
  const std::string type = y["type"].as<std::string>();
  try {
    if (type == "box") {
      y.only_keys({"type", "min", "max"});
      world.add(Box{vec3(y["min"]), vec3(y["max"])});
    } else if (type == "cylinder") {
      y.only_keys({"type", "center", "radius", "z"});
      const Eigen::Vector2d z = vec2(y["z"]);
      world.add(Cylinder{vec2(y["center"]), y["radius"].as<double>(), z.x(), z.y()});
    } else if (type == "gap_wall") {
      y.only_keys({"type", "x", "width", "thickness", "center_y"});
      world.add(GapWall{y["x"].as<double>(), y["width"].as<double>(), y["thickness"].as<double>(),
                        y.get<double>("center_y", 0.0)});
    } else if (type == "forest") {
      y.only_keys({"type", "seed", "count", "radius", "region", "min_gap", "keep_clear"});
      Forest f;
      const int seed = y["seed"].as<int>();
      if (seed < 0) y["seed"].fail("expected a non-negative integer");
      f.seed = std::uint64_t(seed);
      f.count = y["count"].as<int>();
      const Eigen::Vector2d r = vec2(y["radius"]);
      f.radius_min = r.x();
      f.radius_max = r.y();
      const util::Yaml region = y["region"];
      if (region.size() != 2) region.fail("expected [[x, y], [x, y]]");
      f.region_min = vec2(region.at(0));
      f.region_max = vec2(region.at(1));
      f.min_gap = y.get<double>("min_gap", 0.0);
      if (y.has("keep_clear")) {
        const util::Yaml kc = y["keep_clear"];
        for (std::size_t i = 0, n = kc.size_at_most(limits::kMaxKeepClear, "keep_clear points"); i < n; ++i)
          f.keep_clear.push_back(vec3(kc.at(i)));
      }
      world.add(f);
    } else {
      y["type"].fail("unknown obstacle type '" + type + "' (expected box, cylinder, gap_wall, forest)");
    }
  } catch (const std::invalid_argument& e) {
    y.fail(e.what());
  }
}

}  // namespace

World::World(const Eigen::AlignedBox3d& bounds) : bounds_(bounds) {
  if (!finite(bounds.min()) || !finite(bounds.max()) || (bounds.max() - bounds.min()).minCoeff() <= 0.0)
    invalid("world bounds must be finite with min < max on every axis");
  for (const Eigen::Vector3d& corner : {bounds.min(), bounds.max()})
    for (int axis = 0; axis < 3; ++axis)
      if (!limits::within(corner[axis], limits::kMaxWorldCoordinate))
        invalid("world bounds: " +
                limits::outside(std::string(1, "xyz"[axis]), corner[axis], limits::kMaxWorldCoordinate));
}

void World::make_room(std::size_t more) const {
  const std::size_t total = boxes_.size() + cylinders_.size() + more;
  if (total > static_cast<std::size_t>(limits::kMaxObstacles))
    invalid("the world would hold " + limits::too_many(double(total), limits::kMaxObstacles, "obstacles"));
}

World World::from_yaml(const util::Yaml& y) {
  y.only_keys({"bounds", "obstacles"});
  const util::Yaml b = y["bounds"];
  if (b.size() != 2) b.fail("expected [[x, y, z], [x, y, z]]");
  std::optional<World> world;
  try {
    world.emplace(Eigen::AlignedBox3d(vec3(b.at(0)), vec3(b.at(1))));
  } catch (const std::invalid_argument& e) {
    b.fail(e.what());
  }
  if (y.has("obstacles")) {
    const util::Yaml obs = y["obstacles"];
    for (std::size_t i = 0, n = obs.size_at_most(limits::kMaxObstacles, "obstacles"); i < n; ++i)
      add_obstacle(*world, obs.at(i));
  }
  return std::move(*world);
}

void World::add(const Box& b) {
  if (!finite(b.min) || !finite(b.max) || (b.max - b.min).minCoeff() <= 0.0)
    invalid("box: min and max must be finite with min < max on every axis");
  make_room(1);
  boxes_.push_back(b);
}

void World::add(const Cylinder& c) {
  if (!c.center.allFinite() || !std::isfinite(c.radius) || !std::isfinite(c.z0) || !std::isfinite(c.z1))
    invalid("cylinder: non-finite value");
  if (c.radius <= 0.0) invalid("cylinder: radius must be > 0");
  if (c.z1 <= c.z0) invalid("cylinder: z must be [z0, z1] with z0 < z1");
  make_room(1);
  cylinders_.push_back(c);
}

void World::add(const GapWall& w) {
  const Eigen::Vector3d lo = bounds_.min(), hi = bounds_.max();
  if (!std::isfinite(w.x) || !std::isfinite(w.width) || !std::isfinite(w.thickness) || !std::isfinite(w.center_y))
    invalid("gap_wall: non-finite value");
  if (w.width <= 0.0 || w.thickness <= 0.0) invalid("gap_wall: width and thickness must be > 0");
  if (w.x < lo.x() || w.x > hi.x()) invalid("gap_wall: x lies outside the world bounds");
  const double y0 = w.center_y - 0.5 * w.width, y1 = w.center_y + 0.5 * w.width;
  if (y0 <= lo.y() || y1 >= hi.y()) invalid("gap_wall: the opening must lie inside the world's y extent");
  const double x0 = w.x - 0.5 * w.thickness, x1 = w.x + 0.5 * w.thickness;
  make_room(2);
  add(Box{{x0, lo.y(), lo.z()}, {x1, y0, hi.z()}});
  add(Box{{x0, y1, lo.z()}, {x1, hi.y(), hi.z()}});
}

void World::add(const Forest& f) {
  if (!f.region_min.allFinite() || !f.region_max.allFinite() || !std::isfinite(f.radius_min) ||
      !std::isfinite(f.radius_max) || !std::isfinite(f.min_gap))
    invalid("forest: non-finite value");
  if (f.count < 0) invalid("forest: count must be >= 0");
  if (f.radius_min <= 0.0 || f.radius_max < f.radius_min)
    invalid("forest: radius must be [rmin, rmax] with 0 < rmin <= rmax");
  if ((f.region_max - f.region_min).minCoeff() <= 0.0)
    invalid("forest: region must be [[x, y], [x, y]] with min < max");
  if (f.min_gap < 0.0) invalid("forest: min_gap must be >= 0");
  if (f.keep_clear.size() > static_cast<std::size_t>(limits::kMaxKeepClear))
    invalid("forest: " + limits::too_many(double(f.keep_clear.size()), limits::kMaxKeepClear, "keep_clear points"));
  for (const auto& k : f.keep_clear)
    if (!k.allFinite() || k.z() < 0.0) invalid("forest: keep_clear entries are [x, y, r] with r >= 0");
  // Before any tree grows: each attempt tests the trees placed so far, so the work goes with the
  // count squared.
  make_room(static_cast<std::size_t>(f.count));

  std::mt19937_64 rng(f.seed);
  std::vector<Cylinder> trees;
  const long max_attempts = 1000L * std::max(f.count, 1);
  for (long attempt = 0; attempt < max_attempts && int(trees.size()) < f.count; ++attempt) {
    const Eigen::Vector2d c(f.region_min.x() + uniform01(rng) * (f.region_max.x() - f.region_min.x()),
                            f.region_min.y() + uniform01(rng) * (f.region_max.y() - f.region_min.y()));
    const double r = f.radius_min + uniform01(rng) * (f.radius_max - f.radius_min);
    bool free = true;
    for (const auto& k : f.keep_clear) free = free && (c - k.head<2>()).norm() >= k.z() + r;
    for (const auto& t : trees) free = free && (c - t.center).norm() - t.radius - r >= f.min_gap;
    if (free) trees.push_back({c, r, bounds_.min().z(), bounds_.max().z()});
  }
  if (int(trees.size()) < f.count)
    invalid("forest: only " + std::to_string(trees.size()) + " of " + std::to_string(f.count) +
            " trees fit the region with this min_gap and keep_clear");
  cylinders_.insert(cylinders_.end(), trees.begin(), trees.end());
}

double World::distance(const Eigen::Vector3d& p) const {
  if (!finite(p)) return std::numeric_limits<double>::quiet_NaN();
  double d = kInf;
  for (const auto& b : boxes_) d = std::min(d, box_distance(b, p));
  for (const auto& c : cylinders_) d = std::min(d, cylinder_distance(c, p));
  return d;
}

std::optional<double> World::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) const {
  if (!finite(o) || !finite(d) || std::isnan(max_range)) return std::nullopt;
  double best = kInf;
  const double ground = ground_z();
  if (o.z() < ground) return 0.0;
  if (d.z() < 0.0) best = (ground - o.z()) / d.z();
  for (const auto& b : boxes_)
    if (const auto t = box_entry(b, o, d, std::min(best, max_range))) best = std::min(best, *t);
  for (const auto& c : cylinders_)
    if (const auto t = cylinder_entry(c, o, d, std::min(best, max_range))) best = std::min(best, *t);
  if (best > max_range) return std::nullopt;
  return best;
}

}  // namespace dg::sim
