#pragma once
#include <vector>

namespace dg::util {

// The nearest-rank q-quantile (0 < q <= 1) of ascending, non-empty samples: always a measured value.
double nearest_rank(const std::vector<double>& sorted, double q);

}  // namespace dg::util
