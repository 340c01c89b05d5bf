#include "util/close_pairs.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace dg::util {

double closest_pair(const Eigen::Matrix3Xd& points, double reach, std::vector<std::pair<int, int>>* near) {
  double best = std::numeric_limits<double>::infinity();
  if (near) near->clear();
  const int n = static_cast<int>(points.cols());
  if (n < 2) return best;
  Eigen::Index axis = 0;
  (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).maxCoeff(&axis);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return points(axis, a) < points(axis, b); });
  const double wanted = near ? reach : 0.0;
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 1; b < n; ++b) {
      const int j = order[b];
      if (points(axis, j) - points(axis, i) >= std::max(best, wanted)) break;
      const double d = (points.col(i) - points.col(j)).norm();
      best = std::min(best, d);
      if (near && d < reach) near->emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  return best;
}

}  // namespace dg::util
