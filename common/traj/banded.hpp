#pragma once
// Square banded matrix with fixed lower/upper bandwidth and an in-place LU factorization without
// pivoting: O(n) factor and solves, no allocation after reset(). Without pivoting the band does not
// widen; this is safe for systems whose leading pivots stay away from zero, such as the MINCO
// system with its rows ordered as in minco.cpp (checked against dense solves in the tests).
#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace dg::traj {

class BandedSystem {
 public:
  // Right-hand sides: n rows, Cols columns. A compile-time column count (3 for an agent's MINCO, 5
  // for the DVS) lets every row update below unroll into straight-line multiply-adds.
  template <int Cols>
  using Rhs = Eigen::Matrix<double, Eigen::Dynamic, Cols>;

  // n x n, zero-filled, with entries A(i, j) allowed for -lower <= j - i <= upper.
  void reset(int n, int lower, int upper);
  int size() const { return n_; }
  // Entry inside the band (unchecked in the hot path).
  double& operator()(int i, int j) { return band_[static_cast<std::size_t>(i) * width_ + (j - i + lower_)]; }
  double operator()(int i, int j) const { return band_[static_cast<std::size_t>(i) * width_ + (j - i + lower_)]; }

  // A = L U in place. Throws std::runtime_error on a zero or non-finite pivot.
  void factorize();
  // b <- A^-1 b for every column of b (n rows). Requires factorize().
  template <int Cols>
  void solve(Rhs<Cols>& b) const;
  // b <- A^-T b. Requires factorize().
  template <int Cols>
  void solve_transposed(Rhs<Cols>& b) const;

 private:
  int n_ = 0, lower_ = 0, upper_ = 0, width_ = 1;
  std::vector<double> band_;       // row-major, width_ = lower + upper + 1 entries per row
  std::vector<double> inv_pivot_;  // 1 / U(k, k): the substitutions multiply instead of divide
};

// The substitutions are column-oriented (axpy form) and sweep all right-hand sides together: once
// row k is final it is eliminated from the neighbouring rows, Cols x bandwidth independent updates.
// The row-oriented (dot product) form per column is one long chain of dependent multiply-adds and
// runs several times slower at this bandwidth. Zero factors are skipped (subtracting 0 x b changes
// nothing): about half of L's band and two thirds of U's are zero for MINCO.
template <int Cols>
void BandedSystem::solve(Rhs<Cols>& b) const {
  const BandedSystem& a = *this;
  for (int k = 0; k < n_; ++k)
    for (int i = k + 1, last = std::min(n_ - 1, k + lower_); i <= last; ++i)
      if (const double l = a(i, k); l != 0.0) b.row(i) -= l * b.row(k);
  for (int k = n_ - 1; k >= 0; --k) {
    b.row(k) *= inv_pivot_[k];
    for (int i = std::max(0, k - upper_); i < k; ++i)
      if (const double u = a(i, k); u != 0.0) b.row(i) -= u * b.row(k);
  }
}

template <int Cols>
void BandedSystem::solve_transposed(Rhs<Cols>& b) const {
  const BandedSystem& a = *this;
  for (int k = 0; k < n_; ++k) {
    b.row(k) *= inv_pivot_[k];
    for (int i = k + 1, last = std::min(n_ - 1, k + upper_); i <= last; ++i)
      if (const double u = a(k, i); u != 0.0) b.row(i) -= u * b.row(k);
  }
  for (int k = n_ - 1; k > 0; --k)
    for (int i = std::max(0, k - lower_); i < k; ++i)
      if (const double l = a(k, i); l != 0.0) b.row(i) -= l * b.row(k);
}

}  // namespace dg::traj
