#include "map/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dg::map {
namespace {

constexpr float kUnknown = -std::numeric_limits<float>::infinity();
constexpr double kMaxCells = double(1 << 26);

}  // namespace

LocalMap::LocalMap(const LocalMapParams& p) : params_(p) {
  if (!p.size.allFinite() || !std::isfinite(p.resolution) || !std::isfinite(p.max_distance) ||
      !(p.resolution > 0.0) || !(p.max_distance > 0.0))
    throw std::invalid_argument("local map: size, resolution and max_distance must be finite and > 0");
  const Eigen::Vector3d cells = (p.size / p.resolution).array().round();
  if ((cells.array() < 2.0).any() || (cells.array() > 4096.0).any() || cells.prod() > kMaxCells)
    throw std::invalid_argument("local map: the window needs 2 to 4096 cells per axis, 2^26 in all");
  if (!(p.hit > 0.f) || !(p.miss < 0.f) || !(p.clamp_min < 0.f) || !(p.clamp_max > 0.f))
    throw std::invalid_argument("local map: need hit > 0, miss < 0, clamp_min < 0 < clamp_max");
  grid_.resolution = p.resolution;
  grid_.size = cells.cast<int>();
  min_cell_ = -grid_.size / 2;
  grid_.origin = min_cell_.cast<double>() * p.resolution;
  cells_.assign(std::size_t(grid_.cells()), Cell{kUnknown, 0});
  occupied_.assign(cells_.size(), 0);
}

CloudStatus LocalMap::insert(const Eigen::Vector3d& origin, const Points& points) {
  const CloudStatus status = stats_.admit(origin, points, params_.max_points, "local map");
  if (status != CloudStatus::accepted) return status;
  recentre(origin);
  integrate(origin, points);
  return status;
}

const DistanceField& LocalMap::field() const {
  if (field_stale_) field_.compute(grid_, occupied_, params_.max_distance);
  field_stale_ = false;
  return field_;
}

Occupancy LocalMap::occupancy(const Eigen::Vector3d& p) const {
  const Eigen::Vector3i c = grid_.cell(p);
  if (!grid_.contains(c)) return Occupancy::unknown;
  const float v = cells_[std::size_t(grid_.index(c))].log_odds;
  return v == kUnknown ? Occupancy::unknown : v > 0.f ? Occupancy::occupied : Occupancy::free;
}

void LocalMap::recentre(const Eigen::Vector3d& origin) {
  const Eigen::Vector3i min_cell = floor_cell(origin / grid_.resolution) - grid_.size / 2;
  if (min_cell == min_cell_) return;
  field_stale_ = true;
  const Eigen::Vector3i shift = min_cell - min_cell_;  // old index = new index + shift
  const Eigen::Vector3i& n = grid_.size;
  const int x0 = std::max(0, -shift.x()), x1 = std::min(n.x(), n.x() - shift.x());
  // Row by row: the part still in the window is copied, the rest filled, each cell written once.
  const auto move = [&](auto& cells, auto& scratch, auto fill) {
    scratch.resize(cells.size());
    for (int z = 0; z < n.z(); ++z)
      for (int y = 0; y < n.y(); ++y) {
        auto* row = &scratch[std::size_t(grid_.index({0, y, z}))];
        const Eigen::Vector3i old(x0 + shift.x(), y + shift.y(), z + shift.z());
        if (x0 >= x1 || !grid_.contains(old)) {
          std::fill(row, row + n.x(), fill);
          continue;
        }
        std::fill(row, row + x0, fill);
        std::copy_n(&cells[std::size_t(grid_.index(old))], x1 - x0, row + x0);
        std::fill(row + x1, row + n.x(), fill);
      }
    cells.swap(scratch);
  };
  move(cells_, shifted_, Cell{kUnknown, 0});
  move(occupied_, shifted_occupied_, std::uint8_t(0));
  min_cell_ = min_cell;
  grid_.origin = min_cell.cast<double>() * grid_.resolution;
}

void LocalMap::update(long cell, float delta) {
  float& v = cells_[std::size_t(cell)].log_odds;
  v = std::clamp((v == kUnknown ? 0.f : v) + delta, params_.clamp_min, params_.clamp_max);
  const bool occupied = v > 0.f;
  field_stale_ = field_stale_ || occupied != bool(occupied_[std::size_t(cell)]);
  occupied_[std::size_t(cell)] = occupied;
}

void LocalMap::integrate(const Eigen::Vector3d& origin, const Points& points) {
  ++scan_;
  hits_.clear();
  for (const auto& p : points) {
    const Eigen::Vector3i c = grid_.cell(p.cast<double>());
    if (!grid_.contains(c)) continue;
    std::uint32_t& mark = cells_[std::size_t(grid_.index(c))].mark;
    if (mark != 2 * scan_ + 1) hits_.push_back(grid_.index(c));
    mark = 2 * scan_ + 1;
  }
  const Eigen::AlignedBox3d box = grid_.box();
  const Eigen::Vector3i last = grid_.size - Eigen::Vector3i::Ones();
  const Eigen::Vector3d u0 = (origin - grid_.origin) / grid_.resolution;
  const Eigen::Vector3i start = floor_cell(u0).cwiseMax(0).cwiseMin(last);
  const long stride[3] = {1, grid_.size.x(), long(grid_.size.x()) * grid_.size.y()};
  const auto miss = [&](long i) {
    std::uint32_t& mark = cells_[std::size_t(i)].mark;
    if (mark >> 1 == scan_) return;  // hit, or already missed, in this scan
    mark = 2 * scan_;
    update(i, params_.miss);
  };
  // Rays in azimuth order: neighbours walk through the same cells while they are still cached.
  order_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3f d = points[k] - origin.cast<float>();
    order_[k] = {std::atan2(d.y(), d.x()), std::uint32_t(k)};
  }
  std::sort(order_.begin(), order_.end());
  for (const auto& ray : order_) {
    // Clip the ray to the window (the origin is inside it: the window is centred on it).
    const Eigen::Vector3d d = points[ray.second].cast<double>() - origin;
    double t1 = 1.0;
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0.0) t1 = std::min(t1, (box.max()[a] - origin[a]) / d[a]);
      if (d[a] < 0.0) t1 = std::min(t1, (box.min()[a] - origin[a]) / d[a]);
    }
    const Eigen::Vector3d du = t1 * d / grid_.resolution;
    const Eigen::Vector3i end = floor_cell(u0 + du).cwiseMax(0).cwiseMin(last);
    // Amanatides–Woo traversal over cell indices. Each axis takes exactly |end - start| steps
    // toward `end`, so the walk arrives there whatever the rounding of t.
    long i = grid_.index(start), step[3];
    int left[3];
    double t_next[3], t_delta[3];
    for (int a = 0; a < 3; ++a) {
      const int n = end[a] - start[a];
      left[a] = std::abs(n);
      step[a] = n > 0 ? stride[a] : -stride[a];
      t_delta[a] = 1.0 / std::abs(du[a]);
      t_next[a] = n ? (start[a] + (n > 0) - u0[a]) / du[a] : 0.0;
    }
    for (int steps = left[0] + left[1] + left[2]; steps > 0; --steps) {
      miss(i);
      int a = -1;
      for (int b = 0; b < 3; ++b)
        if (left[b] && (a < 0 || t_next[b] < t_next[a])) a = b;
      i += step[a];
      t_next[a] += t_delta[a];
      --left[a];
    }
    miss(i);  // the end cell: a no-op when the point is a hit in it
  }
  for (const long i : hits_) update(i, params_.hit);
}

}  // namespace dg::map
