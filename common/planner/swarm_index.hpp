#pragma once
// Where the other drones' plans can be, by slice of mission time and cell of the ground plane
// [design.md §4.5, issue 34]: the spatial index that lets the swarm term and the conflict checks
// look only at the drones that can come within reach, so that a replan costs the same in a swarm of
// 1000 as in one of 100.
//
// Each plan is swept over every slice of the covered span: a horizontal box that holds where it can
// be at any instant of the slice (sampled, widened by its speed bound over half a sampling step and
// by any jumps between its pieces), entered in the grid cells the box touches. A query gathers the
// plans whose box in the slices it spans comes within `reach` of its own: every plan that can be
// within reach horizontally — which the downwash metric never exceeds — and perhaps a few more, so
// the callers' exact checks give the very same answers as over every plan. A query of a time outside
// the covered span, or of a box too large for the grid, returns every plan.
//
// The plans are held as motion() reads them (planner/terms.hpp): before its start a plan holds its
// start position, past its end it flies on at its final velocity.
#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include "traj/trajectory.hpp"

namespace dg::planner {

class SwarmIndex {
 public:
  // Covers the span from now_ns on.
  explicit SwarmIndex(std::int64_t now_ns = 0);
  // Every plan of `plans` under its position in the vector, covering from now_ns on.
  SwarmIndex(const std::vector<traj::Trajectory>& plans, std::int64_t now_ns);

  // Moves the covered span on when now_ns comes near its end (or is before its start): a query
  // from now_ns up to several seconds ahead stays within it. Every plan is then indexed again.
  void cover(std::int64_t now_ns);
  // id's plan from now on; an empty one removes it. Throws std::invalid_argument unless 3-D.
  void set(int id, traj::Trajectory plan);

  const std::map<int, traj::Trajectory>& plans() const { return plans_; }
  const traj::Trajectory& plan(int id) const { return *entries_.at(id).plan; }  // one of plans()
  // Mission ns at which the plans end (past it they are extrapolated): the first and the last.
  // Both 0 without plans.
  std::int64_t first_end_ns() const { return ends_.empty() ? 0 : *ends_.begin(); }
  std::int64_t last_end_ns() const { return ends_.empty() ? 0 : *ends_.rbegin(); }

  // Into `out` (cleared), in increasing id order, leaving out `self`: the plans that may lie within
  // `reach` of point p (horizontally) at t_ns.
  void near(const Eigen::Vector2d& p, double reach, std::int64_t t_ns, int self, std::vector<int>& out) const;
  // The same for the positions of `plan` over [from_ns, to_ns], each against the others at the same
  // instant. The span is taken a microsecond wider both ways, so that sample times the callers
  // reckon in seconds stay inside.
  void near(const traj::Trajectory& plan, double reach, std::int64_t from_ns, std::int64_t to_ns, int self,
            std::vector<int>& out) const;

 private:
  struct Entry {
    const traj::Trajectory* plan = nullptr;  // in plans_
    double speed = 0.0;                      // speed_bound of the plan
    double jumps = 0.0;                      // position_jumps of the plan
    std::vector<Eigen::AlignedBox2d> boxes;  // per covered slice
  };
  struct Cells {
    Eigen::Vector2i min, max;
    bool wide() const;  // too many to enter: the box goes to its slice's list of wide ones instead
  };

  static Cells cells_of(const Eigen::AlignedBox2d& box);
  static std::uint64_t key(int slice, int x, int y);
  int slice_of(std::int64_t t_ns) const;  // relative to the covered span; may lie outside it
  std::int64_t slice_start_ns(int slice) const;
  void enter(int id, Entry& entry);
  void leave(int id, const Entry& entry);
  // The plans whose box in `slice` (covered) meets `box`, appended to out.
  void gather(int slice, const Eigen::AlignedBox2d& box, std::vector<int>& out) const;
  void all_but(int self, std::vector<int>& out) const;
  static void finish(int self, std::vector<int>& out);  // sorted, unique, without self

  std::int64_t first_slice_ = 0;  // absolute index of the first covered slice
  std::map<int, traj::Trajectory> plans_;
  std::unordered_map<int, Entry> entries_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;  // (slice, cell) -> ids
  std::vector<std::vector<int>> wide_;                         // per slice
  std::multiset<std::int64_t> ends_;
};

}  // namespace dg::planner
