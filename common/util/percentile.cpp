#include "util/percentile.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>

namespace dg::util {

double nearest_rank(const std::vector<double>& sorted, double q) {
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

std::string spread(std::vector<double> samples, const char* unit) {
  if (samples.empty()) return "none";
  std::sort(samples.begin(), samples.end());
  char text[128];
  std::snprintf(text, sizeof text, "p50 %.1f, p99 %.1f, max %.1f %s over %zu", nearest_rank(samples, 0.5),
                nearest_rank(samples, 0.99), samples.back(), unit, samples.size());
  return text;
}

}  // namespace dg::util
