#include "planner/swarm_index.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "planner/terms.hpp"

namespace dg::planner {

namespace {

// The grid's shape decides how fast a query is, never what it finds. A slice of 0.25 s at 2 m/s
// sweeps 0.5 m: with 1 m cells a plan's box touches 1 to 4 cells, and a query at the swarm term's
// reach (0.55 m) 2 to 4. The span, 10 s moved on once less than 7 s of it lie ahead, holds every
// sample of a plan (the nominal horizon is 2.5 s) and re-indexes the swarm every 3 mission seconds.
constexpr std::int64_t kSliceNs = 250'000'000;
constexpr int kSlices = 40;
constexpr std::int64_t kAheadNs = 7'000'000'000;
constexpr double kCell = 1.0;       // m
constexpr double kStep = 0.05;      // s, at most, between the samples of a sweep
constexpr int kMaxCells = 64;       // per box: a wider one (a plan flung far) is checked by every query
constexpr double kRounding = 1e-6;  // m: the callers evaluate the plans at the same instants in other arithmetic

// Holds where `plan` can be over [from_ns, to_ns], horizontally: the samples, widened by the speed bound
// over half a step (no instant is further from a sample) and by the jumps between pieces.
Eigen::AlignedBox2d sweep(const traj::Trajectory& plan, double speed, double jumps, std::int64_t from_ns,
                          std::int64_t to_ns) {
  const double a = plan.local_time(from_ns), b = plan.local_time(to_ns);
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a) / kStep)));
  const double h = (b - a) / steps;
  Eigen::AlignedBox2d box;
  for (int k = 0; k <= steps; ++k) box.extend(Eigen::Vector2d(motion(plan, a + k * h).p.head<2>()));
  const Eigen::Vector2d slack = Eigen::Vector2d::Constant(0.5 * h * speed + jumps + kRounding);
  return {box.min() - slack, box.max() + slack};
}

Eigen::AlignedBox2d widened(const Eigen::AlignedBox2d& box, double reach) {
  return {box.min().array() - reach, box.max().array() + reach};
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

}  // namespace

bool SwarmIndex::Cells::wide() const {
  const Eigen::Vector2i n = max - min + Eigen::Vector2i::Ones();
  return static_cast<long>(n.x()) * n.y() > kMaxCells;
}

SwarmIndex::SwarmIndex(std::int64_t now_ns) : first_slice_(floor_div(now_ns, kSliceNs)), wide_(kSlices) {}

SwarmIndex::SwarmIndex(const std::vector<traj::Trajectory>& plans, std::int64_t now_ns) : SwarmIndex(now_ns) {
  for (std::size_t i = 0; i < plans.size(); ++i) set(static_cast<int>(i), plans[i]);
}

SwarmIndex::Cells SwarmIndex::cells_of(const Eigen::AlignedBox2d& box) {
  // Clamped so that a box flung out of any mission's bounds (limits::kMaxCoordinate is 1e3 m) still
  // gives an int; such a box is wide anyway.
  const auto cell = [](double x) { return static_cast<int>(std::floor(std::clamp(x, -1e6, 1e6) / kCell)); };
  return {{cell(box.min().x()), cell(box.min().y())}, {cell(box.max().x()), cell(box.max().y())}};
}

std::uint64_t SwarmIndex::key(int slice, int x, int y) {
  // Cells 2^24 apart share a key: harmless, as every candidate's box is checked.
  return (static_cast<std::uint64_t>(slice) << 48) | ((static_cast<std::uint64_t>(x) & 0xFFFFFF) << 24) |
         (static_cast<std::uint64_t>(y) & 0xFFFFFF);
}

int SwarmIndex::slice_of(std::int64_t t_ns) const {
  const std::int64_t s = floor_div(t_ns, kSliceNs) - first_slice_;
  return static_cast<int>(std::clamp<std::int64_t>(s, -1, kSlices));
}

std::int64_t SwarmIndex::slice_start_ns(int slice) const { return (first_slice_ + slice) * kSliceNs; }

void SwarmIndex::enter(int id, Entry& entry) {
  const traj::Trajectory& plan = *entry.plan;
  entry.boxes.resize(kSlices);
  for (int s = 0; s < kSlices; ++s) {
    entry.boxes[s] = sweep(plan, entry.speed, entry.jumps, slice_start_ns(s), slice_start_ns(s + 1));
    const Cells c = cells_of(entry.boxes[s]);
    if (c.wide()) {
      wide_[s].push_back(id);
      continue;
    }
    for (int x = c.min.x(); x <= c.max.x(); ++x)
      for (int y = c.min.y(); y <= c.max.y(); ++y) cells_[key(s, x, y)].push_back(id);
  }
}

void SwarmIndex::leave(int id, const Entry& entry) {
  const auto drop = [id](std::vector<int>& ids) {
    if (const auto it = std::find(ids.begin(), ids.end(), id); it != ids.end()) {
      *it = ids.back();  // order within a cell does not matter: queries sort
      ids.pop_back();
    }
  };
  for (int s = 0; s < kSlices; ++s) {
    const Cells c = cells_of(entry.boxes[s]);
    if (c.wide()) {
      drop(wide_[s]);
      continue;
    }
    for (int x = c.min.x(); x <= c.max.x(); ++x)
      for (int y = c.min.y(); y <= c.max.y(); ++y) {
        const auto it = cells_.find(key(s, x, y));
        drop(it->second);
        if (it->second.empty()) cells_.erase(it);
      }
  }
}

void SwarmIndex::cover(std::int64_t now_ns) {
  const int s = slice_of(now_ns);
  if (s >= 0 && slice_start_ns(kSlices) >= now_ns + kAheadNs) return;
  first_slice_ = floor_div(now_ns, kSliceNs);
  cells_.clear();
  for (auto& w : wide_) w.clear();
  for (auto& [id, entry] : entries_) enter(id, entry);
}

void SwarmIndex::set(int id, traj::Trajectory plan) {
  if (const auto it = entries_.find(id); it != entries_.end()) {
    leave(id, it->second);
    entries_.erase(it);
    const traj::Trajectory& old = plans_.at(id);
    ends_.erase(ends_.find(old.t0_ns() + static_cast<std::int64_t>(std::llround(1e9 * old.duration()))));
    plans_.erase(id);
  }
  if (plan.empty()) return;
  if (plan.dim() != 3) throw std::invalid_argument("SwarmIndex: the plans must be 3-D");
  ends_.insert(plan.t0_ns() + static_cast<std::int64_t>(std::llround(1e9 * plan.duration())));
  Entry entry{nullptr, speed_bound(plan), position_jumps(plan), {}};
  entry.plan = &plans_.emplace(id, std::move(plan)).first->second;
  enter(id, entries_.emplace(id, std::move(entry)).first->second);
}

void SwarmIndex::gather(int slice, const Eigen::AlignedBox2d& box, std::vector<int>& out) const {
  const auto meets = [&](int id) { return entries_.at(id).boxes[slice].intersects(box); };
  const Cells c = cells_of(box);
  if (c.wide()) {
    for (const auto& [id, entry] : entries_)
      if (entry.boxes[slice].intersects(box)) out.push_back(id);
    return;
  }
  for (int x = c.min.x(); x <= c.max.x(); ++x)
    for (int y = c.min.y(); y <= c.max.y(); ++y)
      if (const auto it = cells_.find(key(slice, x, y)); it != cells_.end())
        for (int id : it->second)
          if (meets(id)) out.push_back(id);
  for (int id : wide_[slice])
    if (meets(id)) out.push_back(id);
}

void SwarmIndex::all_but(int self, std::vector<int>& out) const {
  out.clear();
  for (const auto& [id, plan] : plans_)
    if (id != self) out.push_back(id);
}

void SwarmIndex::finish(int self, std::vector<int>& out) {
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (const auto it = std::lower_bound(out.begin(), out.end(), self); it != out.end() && *it == self) out.erase(it);
}

void SwarmIndex::near(const Eigen::Vector2d& p, double reach, std::int64_t t_ns, int self,
                      std::vector<int>& out) const {
  const int s = slice_of(t_ns);
  if (s < 0 || s >= kSlices) return all_but(self, out);
  out.clear();
  gather(s, widened(Eigen::AlignedBox2d(p, p), reach), out);
  finish(self, out);
}

void SwarmIndex::near(const traj::Trajectory& plan, double reach, std::int64_t from_ns, std::int64_t to_ns, int self,
                      std::vector<int>& out) const {
  constexpr std::int64_t kWiderNs = 1000;
  from_ns -= kWiderNs;
  to_ns += kWiderNs;
  const int first = slice_of(from_ns), last = slice_of(to_ns);
  if (first < 0 || last >= kSlices) return all_but(self, out);
  out.clear();
  const double speed = speed_bound(plan), jumps = position_jumps(plan);
  for (int s = first; s <= last; ++s) {
    const std::int64_t a = std::max(from_ns, slice_start_ns(s)), b = std::min(to_ns, slice_start_ns(s + 1));
    gather(s, widened(sweep(plan, speed, jumps, a, b), reach), out);
  }
  finish(self, out);
}

}  // namespace dg::planner
