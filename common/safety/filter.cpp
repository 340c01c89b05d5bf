#include "safety/filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dg::safety {
namespace {

// n.a >= b
struct HalfSpace {
  Eigen::Vector3d n;
  double b;
};

void check(const FilterParams& p) {
  const double positive[] = {p.swarm_distance, p.obstacle_distance, p.brake_accel, p.gamma, p.range};
  for (double x : positive)
    if (!std::isfinite(x) || x <= 0.0)
      throw std::invalid_argument("safety filter: distances, brake_accel, gamma and range must be finite and > 0");
  if (!std::isfinite(p.accel_margin) || p.accel_margin < 0.0)
    throw std::invalid_argument("safety filter: accel_margin must be finite and >= 0");
  if (p.max_points < 0) throw std::invalid_argument("safety filter: max_points must be >= 0");
}

// The constraint that keeps `self` at least D from a threat at q moving at v_q; none when out of range.
bool constraint(const Mover& self, const Eigen::Vector3d& q, const Eigen::Vector3d& v_q, double D,
                const FilterParams& p, HalfSpace& out) {
  const Eigen::Vector3d d = self.p - q;
  const double s = d.norm();
  if (s > p.range || s < 1e-9) return false;  // coincident: no direction to push in
  const Eigen::Vector3d n = d / s;
  const Eigen::Vector3d w = self.v - v_q;
  const double closing = n.dot(w);  // > 0: moving apart
  const double A = p.brake_accel;
  if (s <= D) {
    out = {n, A};
    return true;
  }
  const double root = std::sqrt(2.0 * A * (s - D));
  const double h = root + closing;
  // dh/dt = A closing / root + (|w|^2 - closing^2) / s + n.a
  const double drift = A * closing / root + (w.squaredNorm() - closing * closing) / s;
  // No more than the braking counted on: a demand beyond it is one the airframe cannot meet.
  out = {n, std::min(A, -p.gamma * h - drift + p.accel_margin)};
  return true;
}

}  // namespace

FilterParams size_filter(const Sizing& sizing, double r_a, double a_max, double position_sigma, double accel_sigma) {
  const double e = sizing.sigmas * position_sigma;
  FilterParams p{
      2.0 * (r_a + e), r_a + e,          sizing.brake_fraction * a_max, sizing.gamma, sizing.sigmas * accel_sigma,
      sizing.range,    sizing.max_points};
  check(p);
  return p;
}

Filtered filter(const Mover& self, const Eigen::Vector3d& commanded, const std::vector<Mover>& neighbours,
                const std::vector<Eigen::Vector3d>& points, const FilterParams& params) {
  check(params);
  std::vector<HalfSpace> constraints;
  HalfSpace c;
  for (const Mover& o : neighbours)
    if (constraint(self, o.p, o.v, params.swarm_distance, params, c)) constraints.push_back(c);
  std::vector<std::pair<double, const Eigen::Vector3d*>> near;
  for (const Eigen::Vector3d& q : points)
    if (const double s2 = (q - self.p).squaredNorm(); s2 <= params.range * params.range) near.emplace_back(s2, &q);
  const std::size_t keep = std::min(near.size(), static_cast<std::size_t>(params.max_points));
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end(),
                    [](const auto& x, const auto& y) { return x.first < y.first; });
  for (std::size_t i = 0; i < keep; ++i)
    if (constraint(self, *near[i].second, Eigen::Vector3d::Zero(), params.obstacle_distance, params, c))
      constraints.push_back(c);

  Filtered out{commanded, 0.0};
  bool active = false;
  for (const HalfSpace& k : constraints) active = active || k.n.dot(commanded) < k.b;
  if (!active) return out;
  // Dykstra's projections: converges to the nearest point of the intersection when there is one;
  // when there is none (boxed in) the last iterate still leans on every constraint.
  std::vector<Eigen::Vector3d> y(constraints.size(), Eigen::Vector3d::Zero());
  Eigen::Vector3d x = commanded;
  for (int iteration = 0; iteration < 200; ++iteration) {
    double moved = 0.0;
    for (std::size_t k = 0; k < constraints.size(); ++k) {
      const Eigen::Vector3d z = x + y[k];
      const double gap = constraints[k].b - constraints[k].n.dot(z);
      const Eigen::Vector3d next = gap > 0.0 ? Eigen::Vector3d(z + gap * constraints[k].n) : z;
      y[k] = z - next;
      moved = std::max(moved, (next - x).cwiseAbs().maxCoeff());
      x = next;
    }
    if (moved < 1e-9) break;
  }
  out.a = x;
  out.correction = (x - commanded).norm();
  return out;
}

void FilterStats::add(const FilterStats& other) {
  calls += other.calls;
  activations += other.activations;
  max_correction = std::max(max_correction, other.max_correction);
}

void FilterStats::add(const Filtered& f) {
  ++calls;
  if (f.correction > 0.0) ++activations;
  max_correction = std::max(max_correction, f.correction);
}

Neighbourhood::Neighbourhood(double reach) : reach_(reach) {
  if (!(reach > 0.0) || !std::isfinite(reach))
    throw std::invalid_argument("Neighbourhood: reach must be finite and > 0");
}

Eigen::Vector3i Neighbourhood::cell_of(const Eigen::Vector3d& p) const {
  // 2^20 cells of a metre or more each way from the origin hold any mission.
  constexpr double half = double(1 << 20);
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k) c[k] = static_cast<int>(std::clamp(std::floor(p[k] / reach_), -half, half - 1.0));
  return c;
}

std::int64_t Neighbourhood::key(const Eigen::Vector3i& c) {
  constexpr std::int64_t half = std::int64_t(1) << 20, mask = (std::int64_t(1) << 21) - 1;
  std::int64_t key = 0;
  for (int k = 0; k < 3; ++k) key = (key << 21) | ((std::int64_t(c[k]) + half) & mask);
  return key;
}

void Neighbourhood::heard(int id, const Mover& estimate, std::int64_t stamp_ns) {
  if (!estimate.p.allFinite() || !estimate.v.allFinite()) return;
  const std::int64_t cell = key(cell_of(estimate.p));
  const auto [it, fresh] = drones_.try_emplace(id, Heard{estimate, stamp_ns, cell});
  if (!fresh) {
    if (stamp_ns < it->second.stamp_ns) return;
    if (it->second.cell != cell) {
      std::vector<int>& old = cells_[it->second.cell];
      old.erase(std::find(old.begin(), old.end(), id));
      if (old.empty()) cells_.erase(it->second.cell);
    }
  }
  if (fresh || it->second.cell != cell) cells_[cell].push_back(id);
  it->second = {estimate, stamp_ns, cell};
}

void Neighbourhood::forget(int id) {
  const auto it = drones_.find(id);
  if (it == drones_.end()) return;
  std::vector<int>& in = cells_[it->second.cell];
  in.erase(std::find(in.begin(), in.end(), id));
  if (in.empty()) cells_.erase(it->second.cell);
  drones_.erase(it);
}

void Neighbourhood::near(int self, const Eigen::Vector3d& p, std::int64_t t_ns, double max_carry_s,
                         std::vector<std::pair<int, Mover>>& out) const {
  out.clear();
  if (!p.allFinite()) return;
  const Eigen::Vector3i centre = cell_of(p);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto cell = cells_.find(key(centre + Eigen::Vector3i(dx, dy, dz)));
        if (cell == cells_.end()) continue;
        for (const int id : cell->second) {
          const Heard& h = drones_.at(id);
          if (id == self || (h.m.p - p).squaredNorm() > reach_ * reach_) continue;
          const double dt = std::clamp(1e-9 * static_cast<double>(t_ns - h.stamp_ns), 0.0, max_carry_s);
          out.emplace_back(id, Mover{h.m.p + dt * h.m.v, h.m.v});
        }
      }
  // Id order, so that the filter's projections run in an order that does not depend on the cells.
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

Guard::Guard(FilterParams params, const Neighbourhood& heard, int self, double max_carry_s)
    : params_(params), heard_(heard), self_(self), max_carry_s_(max_carry_s) {
  check(params_);
}

void Guard::on_scan(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3f>& points) {
  scan_.clear();
  for (const Eigen::Vector3f& q : points)
    if (const Eigen::Vector3d x = q.cast<double>(); (x - origin).norm() <= params_.range) scan_.push_back(x);
  // Eight times what one call considers: the nearest points move as the drone flies between scans.
  const std::size_t keep = std::min(scan_.size(), 8 * static_cast<std::size_t>(params_.max_points));
  std::partial_sort(scan_.begin(), scan_.begin() + static_cast<std::ptrdiff_t>(keep), scan_.end(),
                    [&](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
                      return (x - origin).squaredNorm() < (y - origin).squaredNorm();
                    });
  scan_.resize(keep);
}

Eigen::Vector3d Guard::operator()(const Mover& self, const Eigen::Vector3d& commanded, std::int64_t t_ns) {
  heard_.near(self_, self.p, t_ns, max_carry_s_, near_);
  now_.clear();
  for (const auto& [id, m] : near_) now_.push_back(m);
  const Filtered f = filter(self, commanded, now_, scan_, params_);
  stats_.add(f);
  return f.a;
}

GuardSet::GuardSet(FilterParams params)
    : params_(params), heard_(std::make_unique<Neighbourhood>(params.range + 1.0)) {}

Guard& GuardSet::add(int id) {
  auto& guard = guards_[id];
  if (!guard) guard = std::make_unique<Guard>(params_, *heard_, id);
  return *guard;
}

void GuardSet::remove(int id) {
  if (const auto it = guards_.find(id); it != guards_.end()) {
    gone_.add(it->second->stats());
    guards_.erase(it);
  }
  heard_->forget(id);
}

void GuardSet::on_odometry(int id, const Mover& estimate, std::int64_t stamp_ns) {
  heard_->heard(id, estimate, stamp_ns);
}

FilterStats GuardSet::stats() const {
  FilterStats s = gone_;
  for (const auto& [id, guard] : guards_) s.add(guard->stats());
  return s;
}

}  // namespace dg::safety
