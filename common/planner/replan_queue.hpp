#pragma once
// The order in which one host replans the drones it hosts. Every cycle each drone once, in id order.
// A drone whose plan a newer one crosses replans again, at most kMaxConflictReplans extra times per
// cycle, and when depends on where the newer plan came from:
// - received from another host: next. That plan is flying already, so the answer cannot wait for the
//   rest of the cycle (five replans, 0.2-0.8 s on a loaded machine, long enough to rear-end a
//   neighbour at 2 m/s).
// - made by this host in this cycle: after the drones still due, so that the answer sees every new
//   plan of the cycle, and not at all if the crossed drone is still due itself. Answered next
//   instead, the in-process runner (one host, in lockstep) lost up to 1.5 s of t_f and 0.05 m of
//   spacing (docs/decisions.md D42).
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
  // `id`'s plan conflicts with one received from another host / made by this host.
  void crossed_by_received(int id);
  void crossed_by_hosted(int id);
  // The drone to replan now; nothing when the cycle is done and no conflict is pending.
  std::optional<int> next();

 private:
  std::deque<int> conflicted_;
  std::deque<int> due_;
  bool extra_allowed(int id);  // counts it

  std::map<int, int> extra_;  // conflict replans this cycle beyond the due one
};

}  // namespace dg::planner
