#pragma once
// MINCO for s = 3 (minimum jerk) in D dimensions [paper III-C, design.md §4.4–4.5; Wang et al. 2022].
// For fixed start/end states (p, v, a), interior waypoints q_1..q_{M-1} and piece durations T, the
// unique minimum-jerk M-piece quintic is the solution of a banded (6M x 6M, bandwidth 6) linear
// system M(T) c = b(q): position at the waypoints, continuity up to snap between pieces, boundary
// states. Solved in O(M); any cost K(c, T) is mapped back to dK/dq and dK/dT with one transposed
// solve (the adjoint), again O(M).
//
// Typical use, once per cost evaluation (buffers are reused, so nothing is allocated after the first
// call with a given M and D):
//   minco.set_parameters(q, T);
//   gc.setZero(); gT.setZero();
//   double K = minco.energy(); minco.add_energy_grad(gc, gT);
//   K += <any cost of minco.coeffs(), T, adding dK/dc to gc and explicit dK/dT to gT>;
//   minco.propagate_grad(gc, gT, gq, gT_total);
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "traj/banded.hpp"
#include "traj/trajectory.hpp"

namespace dg::traj {

// Dim: the dimension D at compile time (3 for an agent, 5 for the DVS: centroid xyz, r, alpha), or
// Eigen::Dynamic for any D at run time (Minco). The two solve the same problem two ways, and the tests
// and dg-bench minco hold one against the other:
// - Minco, the reference, solves the full banded system M(T) c = b(q) above.
// - A fixed D writes each piece in Hermite form, from the states (p, v, a) at its two ends. Position
//   and continuity up to acceleration then hold by construction, and optimality (jerk and snap
//   continuous at every interior waypoint) is a block-tridiagonal system in the interior waypoints'
//   (v, a) alone: M - 1 blocks of 2 x 2, one matrix for all D columns, symmetric positive definite
//   (half the Hessian of the jerk energy in those states), solved by block elimination. That is
//   about a sixth of the banded system's rows, and its adjoint is the same solve.
// Instantiated for 3, 5 and Eigen::Dynamic (minco.cpp).
template <int Dim>
class MincoN {
 public:
  using Coeffs = Eigen::Matrix<double, Eigen::Dynamic, Dim>;     // 6M x D, the layout of Trajectory
  using Waypoints = Eigen::Matrix<double, Dim, Eigen::Dynamic>;  // D x (M-1)

  MincoN() = default;
  MincoN(const Eigen::Ref<const Eigen::MatrixXd>& head, const Eigen::Ref<const Eigen::MatrixXd>& tail, int pieces) {
    set_conditions(head, tail, pieces);
  }

  // head, tail: D x 3, columns position, velocity, acceleration at the start and at the end.
  // Throws std::invalid_argument on mismatched sizes (or D != Dim), pieces < 1 or non-finite states.
  void set_conditions(const Eigen::Ref<const Eigen::MatrixXd>& head, const Eigen::Ref<const Eigen::MatrixXd>& tail,
                      int pieces);
  // q: D x (M-1) interior waypoints, T: M durations (> 0, finite). Computes the coefficients.
  // Throws std::invalid_argument on bad input (the previous solution is then kept), and
  // std::runtime_error if durations are so extreme that the system is numerically singular (no
  // solution is held then; the accessors below throw std::logic_error).
  void set_parameters(const Eigen::Ref<const Eigen::MatrixXd>& q, const Eigen::Ref<const Eigen::VectorXd>& T);

  int dim() const { return static_cast<int>(head_.rows()); }
  int pieces() const { return pieces_; }
  // Coefficients (6M x D) and the durations they were solved for.
  const Coeffs& coeffs() const { return coeffs_; }
  const Eigen::VectorXd& durations() const { return T_; }
  Trajectory trajectory(std::int64_t t0_ns) const { return Trajectory(t0_ns, T_, coeffs_); }

  // Jerk energy: sum over pieces and dimensions of the integral of the squared jerk.
  double energy() const;
  // Adds dE/dc (6M x D) to gc and the explicit dE/dT (M) to gT.
  void add_energy_grad(Coeffs& gc, Eigen::VectorXd& gT) const;
  // From the partial gradients gc = dK/dc and gT = explicit dK/dT of a cost K(c(q, T), T), the total
  // gradients gq = dK/dq (D x (M-1)) and gT_total = dK/dT (M). Outputs are resized if needed.
  void propagate_grad(const Coeffs& gc, const Eigen::VectorXd& gT, Waypoints& gq, Eigen::VectorXd& gT_total);

 private:
  static constexpr bool kReduced = Dim != Eigen::Dynamic;
  using States = Eigen::Matrix<double, Dim, Eigen::Dynamic>;  // D x (M+1), column j: waypoint j

  void require_solved() const;
  void solve_banded(const Eigen::Ref<const Eigen::MatrixXd>& q);
  void solve_reduced(const Eigen::Ref<const Eigen::MatrixXd>& q);
  void propagate_banded(const Coeffs& gc, Waypoints& gq, Eigen::VectorXd& gT_total);
  void propagate_reduced(const Coeffs& gc, Waypoints& gq, Eigen::VectorXd& gT_total);
  // (x_j, y_j) <- H^-1 (x_j, y_j) over the interior waypoints j = 1..M-1: x the velocity rows of
  // each 2 x D block, y the acceleration rows. Requires solve_reduced().
  void solve_blocks(States& x, States& y) const;

  int pieces_ = 0;
  Eigen::Matrix<double, Dim, 3> head_, tail_;
  Eigen::VectorXd T_;
  Coeffs coeffs_;
  bool solved_ = false;
  // The reference: M(T), factorized, and M(T)^-T gc.
  BandedSystem<6, 6> system_;
  Coeffs adjoint_;
  // A fixed D: the states at every waypoint, and H factorized. upper_[i] couples waypoint i to i+1
  // (through piece i; H's lower blocks are its transposes), lower_[j] = upper_[j-1]' S_{j-1}^-1 is
  // the elimination factor, and inv_pivot_[j] = S_j^-1 the inverse of the eliminated diagonal block.
  struct InversePowers {  // 1/T^k of a piece, k = 1..6: the Hermite form is polynomial in them
    double i1, i2, i3, i4, i5, i6;
  };
  States p_, v_, a_;
  States lambda_v_, lambda_a_;  // the adjoint: H^-1 dK/d(v, a)
  std::vector<InversePowers> inv_T_;
  std::vector<Eigen::Matrix2d> upper_, lower_, inv_pivot_;
};

using Minco = MincoN<Eigen::Dynamic>;

extern template class MincoN<Eigen::Dynamic>;
extern template class MincoN<3>;
extern template class MincoN<5>;

}  // namespace dg::traj
