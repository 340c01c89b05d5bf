#pragma once
// Point clouds at the map library's boundary. Points are float, world frame (as in msg::PointCloud);
// the sensor origin is double. Every entry point checks its cloud and rejects a bad one whole —
// never a partial insert — with a counted warning the services report.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dg::map {

using Points = std::vector<Eigen::Vector3f>;

// Most points one cloud may carry (msg::MAX_CLOUD_POINTS, paper V-E: 2000 per 0.2 s).
inline constexpr std::size_t kMaxCloudPoints = 2000;

// A cloud with the origin of the sensor that took it: a scan, or the FoV cut an agent forwards.
struct Cloud {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Points points;
};

enum class CloudStatus { accepted, non_finite, oversize };
const char* to_string(CloudStatus s);

struct CloudStats {
  std::uint64_t accepted = 0;
  std::uint64_t non_finite = 0;  // NaN or inf in the origin or a point
  std::uint64_t oversize = 0;    // more than max_points

  std::uint64_t rejected() const { return non_finite + oversize; }

  // Checks a cloud, counts the outcome and logs a rejection as a warning naming `who`: the first
  // one and then at every power-of-two count, so a faulty sender cannot flood the log.
  CloudStatus admit(const Eigen::Vector3d& origin, const Points& points, std::size_t max_points, const char* who);
};

}  // namespace dg::map
