#pragma once
// The order in which one dg-agent process replans the drones it hosts (issue 9). Every cycle each
// drone once, in id order; a drone whose plan a newer plan crosses goes first, at most
// kMaxConflictReplans extra times per cycle (as in the runner). The caller replans one drone at a
// time and reports conflicts between replans, so a drone answers a neighbour's brake within one
// replan, not after the rest of its host's cycle (five replans, 0.2-0.8 s on a loaded machine,
// long enough to rear-end a neighbour at 2 m/s).
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <vector>

namespace dg::planner {

inline constexpr int kMaxConflictReplans = 2;

class ReplanQueue {
 public:
  // Every drone in `ids` is due once, in this order, but those in `skipped`, which miss this cycle
  // and answer no conflict in it; any replans still pending are dropped.
  void start_cycle(const std::vector<int>& ids, const std::set<int>& skipped = {});
  // `id`'s plan conflicts with a newer one: it goes first. Ignored past the extra replans allowed.
  void conflict(int id);
  // The drone to replan now; nothing when the cycle is done and no conflict is pending.
  std::optional<int> next();

 private:
  std::deque<int> conflicted_;
  std::deque<int> due_;
  std::map<int, int> extra_;  // conflict replans this cycle beyond the due one
};

}  // namespace dg::planner
