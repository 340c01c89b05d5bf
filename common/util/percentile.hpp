#pragma once
#include <string>
#include <vector>

namespace dg::util {

// The nearest-rank q-quantile (0 < q <= 1) of ascending, non-empty samples: always a measured value.
double nearest_rank(const std::vector<double>& sorted, double q);

// "p50 20.0, p99 21.3, max 24.9 <unit> over <n>" of `samples` (any order), "none" when empty: a
// service's closing line.
std::string spread(std::vector<double> samples, const char* unit);

}  // namespace dg::util
