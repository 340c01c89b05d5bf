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

// The substitutions are column-oriented (axpy form) and sweep all right-hand sides together: once
// row k is final it is eliminated from the neighbouring rows, D x bandwidth independent updates. The
// row-oriented (dot product) form per column is one long chain of dependent multiply-adds and runs
// several times slower at this bandwidth.
void BandedSystem::solve(Eigen::Ref<Eigen::MatrixXd> b) const {
  const BandedSystem& a = *this;
  const Eigen::Index D = b.cols();
  for (int k = 0; k < n_; ++k)
    for (int i = k + 1, last = std::min(n_ - 1, k + lower_); i <= last; ++i) {
      const double l = a(i, k);
      for (Eigen::Index c = 0; c < D; ++c) b(i, c) -= l * b(k, c);
    }
  for (int k = n_ - 1; k >= 0; --k) {
    const double ip = inv_pivot_[k];
    for (Eigen::Index c = 0; c < D; ++c) b(k, c) *= ip;
    for (int i = std::max(0, k - upper_); i < k; ++i) {
      const double u = a(i, k);
      for (Eigen::Index c = 0; c < D; ++c) b(i, c) -= u * b(k, c);
    }
  }
}

void BandedSystem::solve_transposed(Eigen::Ref<Eigen::MatrixXd> b) const {
  const BandedSystem& a = *this;
  const Eigen::Index D = b.cols();
  for (int k = 0; k < n_; ++k) {
    const double ip = inv_pivot_[k];
    for (Eigen::Index c = 0; c < D; ++c) b(k, c) *= ip;
    for (int i = k + 1, last = std::min(n_ - 1, k + upper_); i <= last; ++i) {
      const double u = a(k, i);
      for (Eigen::Index c = 0; c < D; ++c) b(i, c) -= u * b(k, c);
    }
  }
  for (int k = n_ - 1; k > 0; --k)
    for (int i = std::max(0, k - lower_); i < k; ++i) {
      const double l = a(k, i);
      for (Eigen::Index c = 0; c < D; ++c) b(i, c) -= l * b(k, c);
    }
}

}  // namespace dg::traj
