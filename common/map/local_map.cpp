#include "map/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dg::map {
namespace {

constexpr std::int16_t kUnknown = std::numeric_limits<std::int16_t>::min();
constexpr float kLogOddsScale = 1024.f;  // log-odds steps of 0.001, far below any update
constexpr std::uint16_t kScans = 1 << 15;  // scan numbers that fit a mark
constexpr double kMaxCells = double(1 << 26);

int mod(int a, int n) { return (a % n + n) % n; }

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
  for (const float x : {p.hit, p.miss, p.clamp_min, p.clamp_max})
    if (!(std::abs(x) * kLogOddsScale >= 1.f && std::abs(x) < 30.f))
      throw std::invalid_argument("local map: log-odds parameters must lie within 0.001 to 30 in magnitude");
  const auto q = [](float x) { return std::int16_t(std::lround(x * kLogOddsScale)); };
  hit_ = q(p.hit);
  miss_ = q(p.miss);
  clamp_min_ = q(p.clamp_min);
  clamp_max_ = q(p.clamp_max);
  grid_.resolution = p.resolution;
  grid_.size = cells.cast<int>();
  min_cell_ = -grid_.size / 2;
  grid_.origin = min_cell_.cast<double>() * p.resolution;
  for (int a = 0; a < 3; ++a) offset_[a] = mod(min_cell_[a], grid_.size[a]);
  cells_.assign(std::size_t(grid_.cells()), Cell{kUnknown, 0});
}

Eigen::Vector3i LocalMap::ring(const Eigen::Vector3i& c) const {
  Eigen::Vector3i r = c + offset_;
  for (int a = 0; a < 3; ++a)
    if (r[a] >= grid_.size[a]) r[a] -= grid_.size[a];
  return r;
}

CloudStatus LocalMap::insert(const Eigen::Vector3d& origin, const Points& points) {
  const CloudStatus status = stats_.admit(origin, points, params_.max_points, "local map");
  if (status != CloudStatus::accepted) return status;
  recentre(origin);
  integrate(origin, points);
  return status;
}

const DistanceField& LocalMap::field() const {
  if (!field_stale_) return field_;
  // Unrolled into window order, a row at a time: a row is at most two runs of slots.
  const Eigen::Vector3i& n = grid_.size;
  window_occupied_.resize(cells_.size());
  const auto occupied = [](const Cell& c) { return std::uint8_t(c.log_odds > 0); };
  for (int z = 0; z < n.z(); ++z)
    for (int y = 0; y < n.y(); ++y) {
      const Cell* row = &cells_[std::size_t(slot({0, y, z}) - offset_.x())];
      std::uint8_t* out = &window_occupied_[std::size_t(grid_.index({0, y, z}))];
      const int split = n.x() - offset_.x();  // window x where the slots wrap to 0
      std::transform(row + offset_.x(), row + n.x(), out, occupied);
      std::transform(row, row + offset_.x(), out + split, occupied);
    }
  field_.compute(grid_, window_occupied_, params_.max_distance);
  field_stale_ = false;
  return field_;
}

Occupancy LocalMap::occupancy(const Eigen::Vector3d& p) const {
  const Eigen::Vector3i c = grid_.cell(p);
  if (!grid_.contains(c)) return Occupancy::unknown;
  const std::int16_t v = cells_[std::size_t(slot(c))].log_odds;
  return v == kUnknown ? Occupancy::unknown : v > 0 ? Occupancy::occupied : Occupancy::free;
}

void LocalMap::recentre(const Eigen::Vector3d& origin) {
  const Eigen::Vector3i min_cell = floor_cell(origin / grid_.resolution) - grid_.size / 2;
  if (min_cell == min_cell_) return;
  field_stale_ = true;
  const Eigen::Vector3i& n = grid_.size;
  const Eigen::Vector3i shift = min_cell - min_cell_;
  min_cell_ = min_cell;
  for (int a = 0; a < 3; ++a) offset_[a] = mod(min_cell_[a], n[a]);
  grid_.origin = min_cell.cast<double>() * grid_.resolution;
  if ((shift.array().abs() >= n.array()).any()) {
    std::fill(cells_.begin(), cells_.end(), Cell{kUnknown, 0});
    return;
  }
  // The slabs of window cells that were not in the old window, axis by axis (their slots held cells
  // that just left); cells in two slabs are reset twice.
  for (int a = 0; a < 3; ++a) {
    const int from = shift[a] > 0 ? n[a] - shift[a] : 0, to = shift[a] > 0 ? n[a] : -shift[a];
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int k = from; k < to; ++k)
      for (int j = 0; j < n[b]; ++j)
        for (int i = 0; i < n[c]; ++i) {
          Eigen::Vector3i cell;
          cell[a] = k;
          cell[b] = j;
          cell[c] = i;
          cells_[std::size_t(slot(cell))] = Cell{kUnknown, 0};
        }
  }
}

void LocalMap::update(long slot, std::int16_t delta) {
  std::int16_t& v = cells_[std::size_t(slot)].log_odds;
  const int was = v == kUnknown ? 0 : v;
  v = std::int16_t(std::clamp(was + delta, int(clamp_min_), int(clamp_max_)));
  field_stale_ = field_stale_ || (v > 0) != (was > 0);
}

void LocalMap::integrate(const Eigen::Vector3d& origin, const Points& points) {
  if (++scan_ == kScans) {  // every hour at 10 Hz: no old mark may read as this scan's
    scan_ = 1;
    for (Cell& c : cells_) c.mark = 0;
  }
  hits_.clear();
  for (const auto& p : points) {
    const Eigen::Vector3i c = grid_.cell(p.cast<double>());
    if (!grid_.contains(c)) continue;
    std::uint16_t& mark = cells_[std::size_t(slot(c))].mark;
    if (mark != 2 * scan_ + 1) hits_.push_back(slot(c));
    mark = std::uint16_t(2 * scan_ + 1);
  }
  const Eigen::AlignedBox3d box = grid_.box();
  const Eigen::Vector3i last = grid_.size - Eigen::Vector3i::Ones();
  const Eigen::Vector3d u0 = (origin - grid_.origin) / grid_.resolution;
  const Eigen::Vector3i start = floor_cell(u0).cwiseMax(0).cwiseMin(last);
  const long stride[3] = {1, grid_.size.x(), long(grid_.size.x()) * grid_.size.y()};
  const auto miss = [&](long i) {
    std::uint16_t& mark = cells_[std::size_t(i)].mark;
    if (mark >> 1 == scan_) return;  // hit, or already missed, in this scan
    mark = std::uint16_t(2 * scan_);
    update(i, miss_);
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
    // Amanatides–Woo traversal over slots. Each axis takes exactly |end - start| steps toward
    // `end`, so the walk arrives there whatever the rounding of t; `wrap` is the slot at which a
    // step along the axis goes around the ring.
    const Eigen::Vector3i r0 = ring(start);
    long i = grid_.index(r0), step[3];
    int left[3], r[3], wrap[3];
    double t_next[3], t_delta[3];
    for (int a = 0; a < 3; ++a) {
      const int n = end[a] - start[a];
      left[a] = std::abs(n);
      step[a] = n > 0 ? stride[a] : -stride[a];
      r[a] = r0[a];
      wrap[a] = n > 0 ? grid_.size[a] - 1 : 0;
      t_delta[a] = 1.0 / std::abs(du[a]);
      t_next[a] = n ? (start[a] + (n > 0) - u0[a]) / du[a] : 0.0;
    }
    for (int steps = left[0] + left[1] + left[2]; steps > 0; --steps) {
      miss(i);
      int a = -1;
      for (int b = 0; b < 3; ++b)
        if (left[b] && (a < 0 || t_next[b] < t_next[a])) a = b;
      if (r[a] == wrap[a]) {
        i -= step[a] * (grid_.size[a] - 1);
        r[a] = grid_.size[a] - 1 - wrap[a];
      } else {
        i += step[a];
        r[a] += step[a] > 0 ? 1 : -1;
      }
      t_next[a] += t_delta[a];
      --left[a];
    }
    miss(i);  // the end cell: a no-op when the point is a hit in it
  }
  for (const long i : hits_) update(i, hit_);
}

}  // namespace dg::map
