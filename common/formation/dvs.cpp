#include "formation/dvs.hpp"

#include <stdexcept>

namespace dg::formation {

Dvs dvs_at(const traj::Trajectory& dvs, std::int64_t t_ns) {
  if (dvs.empty() || dvs.dim() != Dvs::kDim)
    throw std::invalid_argument("dvs_at: expected a non-empty 5-D DVS trajectory");
  return Dvs::from_vector(dvs.position(dvs.local_time(t_ns)));
}

}  // namespace dg::formation
