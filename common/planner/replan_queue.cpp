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

namespace {
bool pending(const std::deque<int>& queue, int id) { return std::find(queue.begin(), queue.end(), id) != queue.end(); }
}  // namespace

bool ReplanQueue::extra_allowed(int id) {
  if (extra_[id] == kMaxConflictReplans) return false;
  ++extra_[id];
  return true;
}

void ReplanQueue::crossed_by_received(int id) {
  if (pending(conflicted_, id)) return;
  if (const auto it = std::find(due_.begin(), due_.end(), id); it != due_.end())
    due_.erase(it);  // its due replan, only sooner
  else if (!extra_allowed(id))
    return;
  conflicted_.push_back(id);
}

void ReplanQueue::crossed_by_hosted(int id) {
  if (pending(conflicted_, id) || pending(due_, id) || !extra_allowed(id)) return;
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
