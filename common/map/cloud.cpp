#include "map/cloud.hpp"

#include <spdlog/spdlog.h>

namespace dg::map {

const char* to_string(CloudStatus s) {
  switch (s) {
    case CloudStatus::accepted:
      return "accepted";
    case CloudStatus::non_finite:
      return "non-finite origin or point";
    case CloudStatus::oversize:
      return "too many points";
  }
  return "?";
}

CloudStatus CloudStats::admit(const Eigen::Vector3d& origin, const Points& points, std::size_t max_points,
                              const char* who) {
  CloudStatus status = CloudStatus::accepted;
  if (points.size() > max_points) {
    status = CloudStatus::oversize;
  } else {
    bool finite = origin.allFinite();
    for (const auto& p : points) finite = finite && p.allFinite();
    if (!finite) status = CloudStatus::non_finite;
  }
  if (status == CloudStatus::accepted) {
    ++accepted;
    return status;
  }
  const std::uint64_t n = ++(status == CloudStatus::oversize ? oversize : non_finite);
  if ((n & (n - 1)) == 0)
    spdlog::warn("{}: rejected a cloud of {} points: {} (limit {}; {} such so far, {} rejected in all)", who,
                 points.size(), to_string(status), max_points, n, rejected());
  return status;
}

}  // namespace dg::map
