#include "traj/banded.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dg::traj {

void BandedSystem::reset(int n, int lower, int upper) {
  if (n < 1 || lower < 0 || upper < 0) throw std::invalid_argument("BandedSystem: bad size or bandwidth");
  n_ = n;
  lower_ = lower;
  upper_ = upper;
  width_ = lower + upper + 1;
  band_.assign(static_cast<std::size_t>(n) * width_, 0.0);
  inv_pivot_.assign(n, 0.0);
}

void BandedSystem::factorize() {
  BandedSystem& a = *this;
  for (int k = 0; k < n_; ++k) {
    const double pivot = a(k, k);
    if (pivot == 0.0 || !std::isfinite(pivot))
      throw std::runtime_error("BandedSystem: singular pivot at row " + std::to_string(k));
    inv_pivot_[k] = 1.0 / pivot;
    const int last_row = std::min(n_ - 1, k + lower_), last_col = std::min(n_ - 1, k + upper_);
    for (int i = k + 1; i <= last_row; ++i) {
      const double l = a(i, k) *= inv_pivot_[k];
      if (l != 0.0)
        for (int j = k + 1; j <= last_col; ++j) a(i, j) -= l * a(k, j);
    }
  }
}

}  // namespace dg::traj
