#include "util/percentile.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace dg::util {

double nearest_rank(const std::vector<double>& sorted, double q) {
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

}  // namespace dg::util
