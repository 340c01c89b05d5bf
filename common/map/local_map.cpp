#include "map/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dg::map {
namespace {

constexpr float kLogOddsScale = 1024.f;    // log-odds steps of 0.001, far below any update
constexpr std::uint16_t kScans = 1 << 15;  // scan numbers that fit a mark
constexpr double kMaxCells = double(1 << 26);
// The distance field's input per window cell (nonzero: an obstacle), and, while it is built, the
// unknown cells not yet decided by shade_unknown().
constexpr std::uint8_t kFree = 0, kOccupied = 1, kShaded = 2, kUndecided = 3;

int mod(int a, int n) { return (a % n + n) % n; }

}  // namespace

LocalMap::LocalMap(const LocalMapParams& p) : params_(p) {
  if (!p.size.allFinite() || !std::isfinite(p.resolution) || !std::isfinite(p.max_distance) || !(p.resolution > 0.0) ||
      !(p.max_distance > 0.0))
    throw std::invalid_argument("local map: size, resolution and max_distance must be finite and > 0");
  if (!(p.unknown_margin >= 0.0) || !(p.unknown_margin <= 1.0))
    throw std::invalid_argument("local map: unknown_margin must be within 0 to 1 m");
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
  const int reach = int(std::floor(p.unknown_margin / p.resolution + 1e-9));
  for (int y = -reach; y <= reach; ++y)
    for (int x = -reach; x <= reach; ++x)
      if ((x || y) && x * x + y * y <= reach * reach) shade_.emplace_back(x, y, 0);
  set_ring();
  cells_.assign(std::size_t(grid_.cells()), Cell{kUnknown, 0});
}

void LocalMap::set_ring() {
  const long stride[3] = {1, grid_.size.x(), long(grid_.size.x()) * grid_.size.y()};
  for (int a = 0; a < 3; ++a) {
    const int n = grid_.size[a];
    offset_[a] = mod(min_cell_[a], n);
    ring_[a].resize(std::size_t(n));
    for (int c = 0; c < n; ++c) ring_[a][std::size_t(c)] = (c + offset_[a]) % n * stride[a];
  }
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
  if (occupied_ == 0) {
    field_.clear(grid_, params_.max_distance);
  } else {
    // Unrolled into window order, a row at a time: a row is at most two runs of slots.
    const Eigen::Vector3i& n = grid_.size;
    window_occupied_.resize(cells_.size());
    const std::uint8_t unknown = shade_.empty() ? kFree : kUndecided;
    const auto flag = [unknown](const Cell& c) {
      return c.log_odds == kUnknown ? unknown : c.log_odds > 0 ? kOccupied : kFree;
    };
    for (int z = 0; z < n.z(); ++z)
      for (int y = 0; y < n.y(); ++y) {
        const Cell* row = &cells_[std::size_t(slot({0, y, z}) - offset_.x())];
        std::uint8_t* out = &window_occupied_[std::size_t(grid_.index({0, y, z}))];
        const int split = n.x() - offset_.x();  // window x where the slots wrap to 0
        std::transform(row + offset_.x(), row + n.x(), out, flag);
        std::transform(row, row + offset_.x(), out + split, flag);
      }
    shade_unknown();
    field_.compute(grid_, window_occupied_, params_.max_distance);
  }
  field_stale_ = false;
  return field_;
}

void LocalMap::shade_unknown() const {
  if (shade_.empty()) return;
  const Eigen::Vector3i& n = grid_.size;
  const auto begin = window_occupied_.begin(), end = window_occupied_.end();
  // Only occupied cells shade, so a shaded one shades nothing; the unknown ones left are free.
  for (auto it = std::find(begin, end, kOccupied); it != end; it = std::find(it + 1, end, kOccupied)) {
    const long i = it - begin;
    const Eigen::Vector3i c(int(i % n.x()), int(i / n.x() % n.y()), int(i / (long(n.x()) * n.y())));
    for (const Eigen::Vector3i& d : shade_) {
      const Eigen::Vector3i q = c + d;
      if ((q.array() < 0).any() || (q.array() >= n.array()).any()) continue;
      std::uint8_t& v = window_occupied_[std::size_t(grid_.index(q))];
      if (v == kUndecided) v = kShaded;
    }
  }
  std::replace(begin, end, kUndecided, kFree);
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
  set_ring();
  grid_.origin = min_cell.cast<double>() * grid_.resolution;
  if ((shift.array().abs() >= n.array()).any()) {
    std::fill(cells_.begin(), cells_.end(), Cell{kUnknown, 0});
    occupied_ = 0;
    return;
  }
  // The slabs of window cells that were not in the old window, axis by axis (their slots held cells
  // that just left), walked in slot order along x; cells in two slabs are reset twice.
  for (int a = 0; a < 3; ++a) {
    if (!shift[a]) continue;
    Eigen::Vector3i from = Eigen::Vector3i::Zero(), to = n;
    from[a] = shift[a] > 0 ? n[a] - shift[a] : 0;
    to[a] = shift[a] > 0 ? n[a] : -shift[a];
    for (int z = from.z(); z < to.z(); ++z)
      for (int y = from.y(); y < to.y(); ++y)
        for (int x = from.x(); x < to.x(); ++x) {
          Cell& leaving = cells_[std::size_t(slot({x, y, z}))];
          occupied_ -= leaving.log_odds > 0;
          leaving = Cell{kUnknown, 0};
        }
  }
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
  constexpr double kNever = std::numeric_limits<double>::infinity();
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
    // Amanatides–Woo traversal. Each axis takes exactly |end - start| steps toward `end`, so the
    // walk arrives there whatever the rounding of t; an axis out of steps never comes next. In
    // scalars, one per axis, so that the step stays in registers and needs no branch.
    const Eigen::Vector3i n = end - start;
    const auto first = [&](int a) { return n[a] ? (start[a] + (n[a] > 0) - u0[a]) / du[a] : kNever; };
    double tx = first(0), ty = first(1), tz = first(2);
    const double dtx = 1.0 / std::abs(du.x()), dty = 1.0 / std::abs(du.y()), dtz = 1.0 / std::abs(du.z());
    int cx = start.x(), cy = start.y(), cz = start.z();
    const int sx = n.x() > 0 ? 1 : -1, sy = n.y() > 0 ? 1 : -1, sz = n.z() > 0 ? 1 : -1;
    int lx = std::abs(n.x()), ly = std::abs(n.y()), lz = std::abs(n.z());
    const long *rx = ring_[0].data(), *ry = ring_[1].data(), *rz = ring_[2].data();
    for (int steps = lx + ly + lz; steps > 0; --steps) {
      miss(rx[cx] + ry[cy] + rz[cz]);
      // The earliest crossing; ties go to the lower axis.
      const bool bx = tx <= ty && tx <= tz, by = !bx && ty <= tz, bz = !bx && !by;
      cx += bx ? sx : 0;
      cy += by ? sy : 0;
      cz += bz ? sz : 0;
      lx -= bx;
      ly -= by;
      lz -= bz;
      tx = !bx ? tx : lx ? tx + dtx : kNever;
      ty = !by ? ty : ly ? ty + dty : kNever;
      tz = !bz ? tz : lz ? tz + dtz : kNever;
    }
    const long i = rx[cx] + ry[cy] + rz[cz];
    miss(i);  // the end cell: a no-op when the point is a hit in it
  }
  for (const long i : hits_) update(i, hit_);
}

}  // namespace dg::map
