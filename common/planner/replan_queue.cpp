#include "planner/replan_queue.hpp"

#include <algorithm>

namespace dg::planner {

void ReplanQueue::start_cycle(const std::vector<int>& ids, const std::set<int>& skipped) {
  conflicted_.clear();
  due_.clear();
  extra_.clear();
  for (int id : ids)
    if (skipped.count(id))
      extra_[id] = kMaxConflictReplans;
    else
      due_.push_back(id);
}

bool ReplanQueue::extra_allowed(int id) {
  if (extra_[id] == kMaxConflictReplans) return false;
  ++extra_[id];
  return true;
}

void ReplanQueue::crossed_by_received(int id) {
  if (std::find(conflicted_.begin(), conflicted_.end(), id) != conflicted_.end()) return;
  if (const auto it = std::find(due_.begin(), due_.end(), id); it != due_.end())
    due_.erase(it);  // its due replan, only sooner
  else if (!extra_allowed(id))
    return;
  conflicted_.push_back(id);
}

void ReplanQueue::crossed_by_hosted(int id) {
  const auto pending = [&](const std::deque<int>& q) { return std::find(q.begin(), q.end(), id) != q.end(); };
  if (pending(conflicted_) || pending(due_) || !extra_allowed(id)) return;
  due_.push_back(id);
}

std::optional<int> ReplanQueue::next() {
  for (auto* queue : {&conflicted_, &due_}) {
    if (queue->empty()) continue;
    const int id = queue->front();
    queue->pop_front();
    return id;
  }
  return std::nullopt;
}

}  // namespace dg::planner
