#include "sim/cut_off.hpp"

#include <algorithm>

namespace dg::sim {

CutOff::CutOff(double window_s) : planner_(window_s), operator_join_(window_s) {}

void CutOff::on_join(int id) { joined_.insert(id); }

void CutOff::on_assigned(int id) { assigned_.insert(id); }

void CutOff::update(std::int64_t now_ns, bool flying, bool planned) {
  const bool unjoined = std::any_of(assigned_.begin(), assigned_.end(), [&](int id) { return !joined_.count(id); });
  planner_.update(now_ns, flying, 0, planned);
  operator_join_.update(now_ns, unjoined, 0, false);
}

std::optional<std::string> CutOff::why(std::int64_t now_ns) const {
  if (planner_.cut_off(now_ns)) return "no plan for its drones since they joined";
  if (operator_join_.cut_off(now_ns)) return "drones dg-paas assigned never joined here";
  return std::nullopt;
}

}  // namespace dg::sim
