#pragma once
// Square banded matrix with fixed lower/upper bandwidth and an in-place LU factorization without
// pivoting: O(n) factor and solves, no allocation after reset(). Without pivoting the band does not
// widen; this is safe for systems whose leading pivots stay away from zero, such as the MINCO
// system with its rows ordered as in minco.cpp (checked against dense solves in the tests).
#include <Eigen/Core>

#include <vector>

namespace dg::traj {

class BandedSystem {
 public:
  // n x n, zero-filled, with entries A(i, j) allowed for -lower <= j - i <= upper.
  void reset(int n, int lower, int upper);
  int size() const { return n_; }
  // Entry inside the band (unchecked in the hot path).
  double& operator()(int i, int j) { return band_[static_cast<std::size_t>(i) * width_ + (j - i + lower_)]; }
  double operator()(int i, int j) const { return band_[static_cast<std::size_t>(i) * width_ + (j - i + lower_)]; }

  // A = L U in place. Throws std::runtime_error on a zero or non-finite pivot.
  void factorize();
  // b <- A^-1 b for every column of b (n rows). Requires factorize().
  void solve(Eigen::Ref<Eigen::MatrixXd> b) const;
  // b <- A^-T b. Requires factorize().
  void solve_transposed(Eigen::Ref<Eigen::MatrixXd> b) const;

 private:
  int n_ = 0, lower_ = 0, upper_ = 0, width_ = 1;
  std::vector<double> band_;       // row-major, width_ = lower + upper + 1 entries per row
  std::vector<double> inv_pivot_;  // 1 / U(k, k): the substitutions multiply instead of divide
};

}  // namespace dg::traj
