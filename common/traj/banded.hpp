#pragma once
// Square banded matrix with Lower subdiagonals and Upper superdiagonals, and an in-place LU
// factorization without pivoting: O(n) factor and solves, no allocation after reset(). Without
// pivoting the band does not widen; this is safe for systems whose leading pivots stay away from
// zero, such as the MINCO system with its rows ordered as in minco.cpp (checked against dense solves
// in the tests). The bandwidths are compile-time constants so that the loops over the band unroll.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dg::traj {

template <int Lower, int Upper>
class BandedSystem {
 public:
  // Right-hand sides: n rows, Cols columns. A compile-time column count (3 for an agent's MINCO, 5
  // for the DVS) lets every row update unroll into straight-line multiply-adds.
  template <int Cols>
  using Rhs = Eigen::Matrix<double, Eigen::Dynamic, Cols>;
  // A row of b as the substitutions hold it while they eliminate it from its neighbours: a copy when
  // its size is fixed (it stays in registers across the updates), a view otherwise (a copy would
  // allocate).
  template <int Cols>
  using Row =
      std::conditional_t<Cols == Eigen::Dynamic, typename Rhs<Cols>::ConstRowXpr, Eigen::Matrix<double, 1, Cols>>;

  // n x n, zero-filled.
  void reset(int n);
  int size() const { return n_; }
  // Entry inside the band, -Lower <= j - i <= Upper (unchecked in the hot path).
  double& operator()(int i, int j) { return band_[static_cast<std::size_t>(i) * kWidth + (j - i + Lower)]; }
  double operator()(int i, int j) const { return band_[static_cast<std::size_t>(i) * kWidth + (j - i + Lower)]; }

  // A = L U in place. Throws std::runtime_error on a zero or non-finite pivot.
  void factorize();
  // b <- A^-1 b for every column of b (n rows). Requires factorize().
  template <int Cols>
  void solve(Rhs<Cols>& b) const;
  // b <- A^-T b. Requires factorize().
  template <int Cols>
  void solve_transposed(Rhs<Cols>& b) const;

 private:
  static constexpr int kWidth = Lower + Upper + 1;
  int n_ = 0;
  std::vector<double> band_;       // row-major, kWidth entries per row
  std::vector<double> inv_pivot_;  // 1 / U(k, k): the substitutions multiply instead of divide
};

template <int Lower, int Upper>
void BandedSystem<Lower, Upper>::reset(int n) {
  if (n < 1) throw std::invalid_argument("BandedSystem: bad size " + std::to_string(n));
  n_ = n;
  band_.assign(static_cast<std::size_t>(n) * kWidth, 0.0);
  inv_pivot_.assign(n, 0.0);
}

template <int Lower, int Upper>
void BandedSystem<Lower, Upper>::factorize() {
  BandedSystem& a = *this;
  for (int k = 0; k < n_; ++k) {
    const double pivot = a(k, k);
    if (pivot == 0.0 || !std::isfinite(pivot))
      throw std::runtime_error("BandedSystem: singular pivot at row " + std::to_string(k));
    inv_pivot_[k] = 1.0 / pivot;
    // Row k right of the diagonal: near the bottom it reaches past column n - 1, entries that are
    // zero and stay so, which lets every update below be one fixed-size vector operation.
    const Eigen::Map<const Eigen::Matrix<double, Upper, 1>> pivot_row(&a(k, k + 1));
    for (int i = k + 1, last = std::min(n_ - 1, k + Lower); i <= last; ++i)
      if (const double l = a(i, k) *= inv_pivot_[k]; l != 0.0)
        Eigen::Map<Eigen::Matrix<double, Upper, 1>>(&a(i, k + 1)) -= l * pivot_row;
  }
}

// The substitutions are column-oriented (axpy form) and sweep all right-hand sides together: once
// row k is final it is eliminated from the neighbouring rows, Cols x bandwidth independent updates.
// The row-oriented (dot product) form per column is one long chain of dependent multiply-adds and
// runs several times slower at this bandwidth. Zero factors are skipped (subtracting 0 x b changes
// nothing): about half of L's band and two thirds of U's are zero for MINCO.
template <int Lower, int Upper>
template <int Cols>
void BandedSystem<Lower, Upper>::solve(Rhs<Cols>& b) const {
  const BandedSystem& a = *this;
  for (int k = 0; k < n_; ++k) {
    const Row<Cols> bk = std::as_const(b).row(k);
    for (int i = k + 1, last = std::min(n_ - 1, k + Lower); i <= last; ++i)
      if (const double l = a(i, k); l != 0.0) b.row(i) -= l * bk;
  }
  for (int k = n_ - 1; k >= 0; --k) {
    b.row(k) *= inv_pivot_[k];
    const Row<Cols> bk = std::as_const(b).row(k);
    for (int i = std::max(0, k - Upper); i < k; ++i)
      if (const double u = a(i, k); u != 0.0) b.row(i) -= u * bk;
  }
}

template <int Lower, int Upper>
template <int Cols>
void BandedSystem<Lower, Upper>::solve_transposed(Rhs<Cols>& b) const {
  const BandedSystem& a = *this;
  for (int k = 0; k < n_; ++k) {
    b.row(k) *= inv_pivot_[k];
    const Row<Cols> bk = std::as_const(b).row(k);
    for (int i = k + 1, last = std::min(n_ - 1, k + Upper); i <= last; ++i)
      if (const double u = a(k, i); u != 0.0) b.row(i) -= u * bk;
  }
  for (int k = n_ - 1; k > 0; --k) {
    const Row<Cols> bk = std::as_const(b).row(k);
    for (int i = std::max(0, k - Lower); i < k; ++i)
      if (const double l = a(k, i); l != 0.0) b.row(i) -= l * bk;
  }
}

}  // namespace dg::traj
